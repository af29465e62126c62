#pragma once
#include <string>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

namespace bsr::vtk {

// A prop model (VTK XML polydata, .vtp): the stereotactic frame, the wand. Throws bsr::Error
// naming the file when VTK reports an error or the model has no polygons.
vtkSmartPointer<vtkPolyData> load_model(const std::string& path);

}  // namespace bsr::vtk
