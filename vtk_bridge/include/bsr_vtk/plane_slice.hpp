#pragma once
#include <vector>

#include <glm/glm.hpp>

#include "bsr/frame.hpp"
#include "bsr/substance.hpp"
#include "bsr/volume.hpp"

namespace bsr::vtk {

// The slice a clinician reads: the plane widget's rectangle (origin, point1, point2, in world
// mm) resliced through the grid. Intensities, trilinear, as grey over the volume's range
// (label-only volumes: each substance's colour, darkened); the outline of every visible
// substance in its colour; outside the grid black. One pixel per smallest voxel spacing, the
// longer side at most max_side pixels. Rows top-first: point2's edge at the top, origin at
// the bottom left. Frame::substance holds the substance under each pixel. `normalise` is the
// volume's intensity_normalisation(), passed in because a slice follows every plane move and
// the range is a pass over the whole volume. `label_fill` (0..1) lays each visible
// substance's colour over the intensities at that opacity, inside its outline (0: outlines
// only); label-only volumes are filled regardless.
Frame plane_slice(const Volume& volume, const IntensityNormalisation& normalise,
                  const std::vector<Substance>& substances, const glm::dvec3& origin,
                  const glm::dvec3& point1, const glm::dvec3& point2, int max_side = 512,
                  float label_fill = 0.0f);

}  // namespace bsr::vtk
