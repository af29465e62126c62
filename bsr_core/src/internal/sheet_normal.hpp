#pragma once
// Stage 1's normal for a voxel of a layer one voxel thick (sheet_normal.cpp), where every
// gradient across the layer cancels: the normal of the sheet the substance's voxels form about
// it. normal_of_voxel (surface_stage.cpp) takes it as the shading normal.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "bsr/volume.hpp"

namespace bsr::detail {

// The axes along which a one-voxel layer takes its sheet's normal, and the ball it gathers
// over, bound to the grid once per request (BoundKernels).
struct LayerBall {
  // Per voxel of the ball: its offset's moments in index units (1, x, y, z, xx, xy, xz, yy,
  // yz, zz), its offset and its linear offset.
  std::vector<std::array<std::int32_t, 10>> moments;
  std::vector<std::array<int, 3>> offsets;
  std::vector<std::int64_t> linear;
  int reach[3] = {1, 1, 1};
  bool axis[3] = {false, false, false};

  static LayerBall for_grid(const Volume& volume);
};

// Whether surface voxel (i, j, k) of `label` is a layer one voxel thick along one of
// ball.axis, with one material on both sides of it there.
bool one_voxel_layer(const Volume& volume, const LayerBall& ball, std::uint16_t label,
                     std::int64_t i, std::int64_t j, std::int64_t k);

// The sheet's unit normal (grid axes) at that voxel; false where the ball's voxels are too few
// or do not form a sheet.
bool layer_normal(const Volume& volume, const LayerBall& ball, std::uint16_t label, std::int64_t i,
                  std::int64_t j, std::int64_t k, glm::dvec3& out);

}  // namespace bsr::detail
