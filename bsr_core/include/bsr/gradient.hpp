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

// Gradient of the indicator of `label` (1 inside, 0 outside) by the next larger
// Zucker-Hummel operator than `character` asks for (central difference -> 3x3x3, 3x3x3 ->
// 5x5x5, 5x5x5 -> 7x7x7): label-only volumes have no intensity, and a binary mask's staircase
// needs the wider support (measured on the phantom: 5.4 degrees mean error, 7.6 without it).
glm::dvec3 label_gradient(const Volume& volume, std::int64_t i, std::int64_t j, std::int64_t k,
                          std::uint16_t label, SurfaceCharacter character);

}  // namespace bsr
