#pragma once
// The surfaces' normal pass: the fragment shader writes the normal it shades with (VTK's
// interpolated point normal, normalised and turned toward the viewer on back faces, in view
// coordinates) as the colour, n / 2 + 1/2 per component, so that the normals a VTK surface
// view shows can be read back and measured as BSR's are. 8 bits per component put a normal
// within 1/255 per component of the shader's: under 0.3 degrees.
#include <vtkActor.h>

#include <glm/glm.hpp>

namespace bsr::vtk::detail {

// For a lit actor (the pass reads the lighting's normal); off until set_normal_pass.
void add_normal_pass(vtkActor* actor);
void set_normal_pass(vtkActor* actor, bool on);

// A pixel's colour (0..255 per channel) back to the unit view-coordinate normal it encodes;
// zero where it encodes none (a length far from 1).
glm::dvec3 decode_normal(const unsigned char rgb[3]);

}  // namespace bsr::vtk::detail
