#pragma once
#include <string>

#include <vtkImageData.h>
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>

#include "bsr/frame.hpp"

namespace bsr::vtk {

// A copy of the frame's RGBA as a 4-component unsigned char vtkImageData. VTK images have
// their first row at the bottom, BSR frames at the top, so rows are flipped.
vtkSmartPointer<vtkImageData> frame_to_image(const Frame& frame);

// Writes the frame as an RGB PNG through vtkPNGWriter, atomically: a temporary file in the same
// folder, renamed over `path` only once VTK reports success. Throws bsr::Error naming the
// file on any failure, and leaves an existing file untouched.
void write_png(const Frame& frame, const std::string& path);

// The window's front-to-be-shown pixels (its last Render) as a frame: RGB, rows top-first
// (VTK's first row is the bottom), alpha 255. Throws bsr::Error if VTK returns another size.
Frame read_window(vtkRenderWindow* window);

// Reads an RGB or RGBA PNG (vtkPNGReader) into a frame's rgba, rows top-first. Throws
// bsr::Error naming the file when VTK cannot read it.
Frame read_png(const std::string& path);

}  // namespace bsr::vtk
