#pragma once
// The cut's cap in the VTK views: the clip polygon resliced through the grid into a texture
// on one quad (a quarter voxel per texel, nearest sampling), each texel that lies in a
// visible, permeable substance coloured as BSR paints the cut (the original intensity
// through the substance's center/window, its colour without intensities, or its identity
// colour) and as transparent as the substance (opaque in identity colours). One quad per
// texel, as it was, cost about 80 ms a frame on llvmpipe for the frog's whole section.
#include <vector>

#include <vtkActor.h>
#include <vtkSmartPointer.h>
#include <glm/glm.hpp>

#include "bsr/clip_polygon.hpp"
#include "bsr/substance.hpp"
#include "bsr/volume.hpp"

namespace bsr::vtk::detail {

// The part of the cut's plane the cap covers, in order: the polygon itself, or for a
// whole-plane cut the plane's section of the grid's box (the voxels' extent, index -0.5 to
// n - 0.5 on each axis), 3 to 6 vertices; empty where the plane misses the box. n: the
// polygon's unit normal.
std::vector<glm::dvec3> cap_outline(const Volume& volume, const ClipPolygon& clip,
                                    const glm::dvec3& n);

// n: the polygon's unit normal. Null where the polygon meets no such voxel.
vtkSmartPointer<vtkActor> make_clip_cap(const Volume& volume,
                                        const std::vector<Substance>& substances,
                                        const std::vector<glm::dvec3>& polygon, const glm::dvec3& n,
                                        const IntensityNormalisation& intensity,
                                        bool identity_colours);
// The geometry pass's cap: one opaque colour (flat), or its texels (not flat).
void set_cap_flat(vtkActor* cap, bool flat, const glm::dvec3& rgb);

}  // namespace bsr::vtk::detail
