#pragma once
#include <cstdint>

#include <glm/glm.hpp>

#include "bsr/substance.hpp"
#include "bsr/volume.hpp"

namespace bsr {

// Intensity gradient at voxel (i, j, k) by the operator of `character`, in mm^-1 along the
// grid axes (not yet rotated by the volume's direction). Every operator is normalised per
// axis with the voxel spacing, so it is exact on a linear ramp for any spacing. Samples
// outside the grid repeat the border voxel. Needs intensities.
glm::dvec3 intensity_gradient(const Volume& volume, std::int64_t i, std::int64_t j, std::int64_t k,
                              SurfaceCharacter character);

}  // namespace bsr
