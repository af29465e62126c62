#pragma once
// The cut's cap in the VTK views: the clip polygon resliced through the grid, one opaque quad
// per texel that lies in a visible, permeable substance, coloured as BSR paints the cut (the
// original intensity through the substance's center/window, its colour without intensities,
// or its identity colour).
#include <vector>

#include <vtkActor.h>
#include <vtkSmartPointer.h>
#include <glm/glm.hpp>

#include "bsr/substance.hpp"
#include "bsr/volume.hpp"

namespace bsr::vtk::detail {

// n: the polygon's unit normal. Null where the polygon meets no such voxel.
vtkSmartPointer<vtkActor> make_clip_cap(const Volume& volume,
                                        const std::vector<Substance>& substances,
                                        const std::vector<glm::dvec3>& polygon, const glm::dvec3& n,
                                        const IntensityNormalisation& intensity,
                                        bool identity_colours);

}  // namespace bsr::vtk::detail
