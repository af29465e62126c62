// Stage 1c: each surface voxel's curvature, from its neighbours' normals (stages.hpp).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "internal/stages.hpp"

namespace bsr::detail {

// The curvature of the surface at each voxel of set[begin, end), one slice's run of the set, from
// the normals of its face neighbours that are surface voxels of the same substance (the set is
// sorted by linear index, so the neighbours one row and one slice away are found by four cursors
// that only move forward). For a neighbour at world offset d with normal n_d, (n_d - n) . d is
// |d|^2 / R on a sphere of radius R, whatever d's direction (n = (x - c) / R there); the estimate
// is sum (n_d - n) . d / sum |d|^2, so the thick slices' far neighbours, whose normals differ
// most, weigh most. A neighbour whose normal is more than 60 degrees from the voxel's lies on
// another sheet (the far side of a wall thinner than the neighbourhood) and is left out. Its
// cost, three alternating runs of BM_SurfaceDetermination on a busy machine (2026-12-25): stage 1
// of the 256^3 head 345-366 ms against 319-325 on one thread, 171-189 against 143-169 on two;
// 512x512x200 859-868 against 833-856 and 511-551 against 503-546.
void estimate_curvature(const Volume& volume, SurfaceSet& set, std::size_t begin, std::size_t end) {
  const std::int64_t nx = volume.dims[0], ny = volume.dims[1], nz = volume.dims[2];
  const std::vector<VoxelPos>& pos = set.pos;
  const glm::vec3* const normals = set.unit_normal.data();
  const std::size_t n = pos.size();
  const auto linear = [&](const VoxelPos& p) {
    return static_cast<std::int64_t>(p.x) +
           nx * (static_cast<std::int64_t>(p.y) + ny * static_cast<std::int64_t>(p.z));
  };
  // The world offset of the +a face neighbour.
  glm::vec3 step[3];
  for (int a = 0; a < 3; ++a) {
    glm::dvec3 e(0.0);
    e[a] = volume.spacing[a];
    step[a] = glm::vec3(volume.direction * e);
  }
  // The cursors of the neighbours at -y, +y, -z and +z.
  const std::int64_t offset[4] = {-nx, nx, -nx * ny, nx * ny};
  std::size_t at[4];
  const std::int64_t first = linear(pos[begin]);
  for (int k = 0; k < 4; ++k) {
    const std::int64_t target = first + offset[k];
    at[k] = static_cast<std::size_t>(
        std::partition_point(pos.begin(), pos.end(),
                             [&](const VoxelPos& p) { return linear(p) < target; }) -
        pos.begin());
  }
  for (std::size_t v = begin; v < end; ++v) {
    const VoxelPos& p = pos[v];
    const std::int64_t here = linear(p);
    const glm::vec3 nv = normals[v];
    float num = 0.0f, den = 0.0f;
    const auto add = [&](std::size_t j, const glm::vec3& d) {
      const glm::vec3 nj = normals[j];
      if (glm::dot(nj, nv) < 0.5f) return;
      num += glm::dot(nj - nv, d);
      den += glm::dot(d, d);
    };
    if (p.x > 0 && v > 0 && linear(pos[v - 1]) == here - 1) add(v - 1, -step[0]);
    if (p.x + 1 < nx && v + 1 < n && linear(pos[v + 1]) == here + 1) add(v + 1, step[0]);
    const bool inside[4] = {p.y > 0, p.y + 1 < ny, p.z > 0, p.z + 1 < nz};
    for (int k = 0; k < 4; ++k) {
      const std::int64_t target = here + offset[k];
      while (at[k] < n && linear(pos[at[k]]) < target) ++at[k];
      if (inside[k] && at[k] < n && linear(pos[at[k]]) == target) {
        const glm::vec3& d = step[1 + k / 2];
        add(at[k], k % 2 == 0 ? -d : d);
      }
    }
    set.plane[v].curvature = den > 0.0f ? num / den : 0.0f;
  }
}

}  // namespace bsr::detail
