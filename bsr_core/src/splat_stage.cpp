// Stage 3: splatting each projected voxel's footprint into its substance's z-buffer.
#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>

#include "internal/stages.hpp"

namespace bsr::detail {

namespace {

// Deterministic under any thread interleaving: min is commutative, and the key orders by
// depth first and surface-list index (so voxel index) second.
inline void atomic_min(std::uint64_t& slot, std::uint64_t key) {
  std::atomic_ref<std::uint64_t> ref(slot);
  std::uint64_t cur = ref.load(std::memory_order_relaxed);
  while (key < cur && !ref.compare_exchange_weak(cur, key, std::memory_order_relaxed)) {
  }
}

}  // namespace

void splat_voxels(const std::vector<ProjectedVoxel>& projected,
                  const std::vector<std::uint32_t>& chunk_counts, std::size_t chunk,
                  const ProjectionResult& extent, const ViewTransform& vt,
                  const FootprintTable& footprint, SubstanceBuffer& buffer, int threads) {
  assert(chunk > 0);
  buffer.tiles.clear();
  if (extent.u_max < extent.u_min) {
    buffer.x0 = buffer.y0 = buffer.w = buffer.h = 0;
    buffer.key.clear();
    buffer.shade.clear();
    return;
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(extent.u_min - footprint.half_width())) - 1);
  const int y0 = std::max(0, static_cast<int>(std::floor(extent.v_min - footprint.half_height())) - 1);
  const int x1 = std::min(vt.width, static_cast<int>(std::ceil(extent.u_max + footprint.half_width())) + 2);
  const int y1 = std::min(vt.height, static_cast<int>(std::ceil(extent.v_max + footprint.half_height())) + 2);
  buffer.x0 = x0;
  buffer.y0 = y0;
  buffer.w = std::max(0, x1 - x0);
  buffer.h = std::max(0, y1 - y0);
  const std::size_t area = static_cast<std::size_t>(buffer.w) * buffer.h;
  buffer.key.assign(area, kEmptyKey);
  buffer.shade.resize(area);
  if (area == 0) return;

  const int phases = footprint.phases();
  const int bw = buffer.w, bh = buffer.h;
  const std::size_t chunks = chunk_counts.size();
  std::uint64_t* keys = buffer.key.data();
  const int planes = vt.front_plane_count;
  const glm::dvec3 pl0 = vt.front_planes[0], pl1 = vt.front_planes[1], pl2 = vt.front_planes[2];
  const double half_depth = vt.half_depth_extent_mm;

#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    const ProjectedVoxel* src = projected.data() + c * chunk;
    const std::uint32_t count = chunk_counts[c];
    for (std::uint32_t i = 0; i < count; ++i) {
      const ProjectedVoxel& pv = src[i];
      const double fu_floor = std::floor(static_cast<double>(pv.u));
      const double fv_floor = std::floor(static_cast<double>(pv.v));
      const int iu = static_cast<int>(fu_floor);
      const int iv = static_cast<int>(fv_floor);
      const int pu = std::min(phases - 1, static_cast<int>((pv.u - fu_floor) * phases));
      const int pvp = std::min(phases - 1, static_cast<int>((pv.v - fv_floor) * phases));
      const int phase = pvp * phases + pu;
      for (const auto* s = footprint.begin(phase); s != footprint.end(phase); ++s) {
        const int y = iv + s->dy - y0;
        if (y < 0 || y >= bh) continue;
        const int xa = std::max(0, iu + s->x0 - x0);
        const int xb = std::min(bw - 1, iu + s->x1 - x0);
        const double dv = (y + y0) + 0.5 - pv.v;
        for (int x = xa; x <= xb; ++x) {
          const double du = (x + x0) + 0.5 - pv.u;
          // Depth where the pixel's ray enters the voxel box: the union of the substance's
          // boxes then has its exact front surface in the buffer, not a voxel-centre staircase.
          double dw = pl0.x + pl0.y * du + pl0.z * dv;
          if (planes > 1) dw = std::max(dw, pl1.x + pl1.y * du + pl1.z * dv);
          if (planes > 2) dw = std::max(dw, pl2.x + pl2.y * du + pl2.z * dv);
          dw = std::clamp(dw, -half_depth, half_depth);
          const auto depth = static_cast<float>(pv.w + dw);
          const std::uint64_t key =
              (static_cast<std::uint64_t>(ordered_bits(depth)) << 32) | pv.index;
          atomic_min(keys[static_cast<std::size_t>(y) * bw + x], key);
        }
      }
    }
  }

  // Tiles with coverage, so compositing skips substances absent from a tile.
  const int tx0 = x0 / kTileSize, ty0 = y0 / kTileSize;
  const int tx1 = (x0 + bw - 1) / kTileSize, ty1 = (y0 + bh - 1) / kTileSize;
  const int tiles_x = (vt.width + kTileSize - 1) / kTileSize;
  for (int ty = ty0; ty <= ty1; ++ty) {
    for (int tx = tx0; tx <= tx1; ++tx) {
      const int ya = std::max(ty * kTileSize, y0) - y0;
      const int yb = std::min((ty + 1) * kTileSize, y0 + bh) - y0;
      const int xa = std::max(tx * kTileSize, x0) - x0;
      const int xb = std::min((tx + 1) * kTileSize, x0 + bw) - x0;
      bool any = false;
      for (int y = ya; y < yb && !any; ++y) {
        const std::uint64_t* row = keys + static_cast<std::size_t>(y) * bw;
        for (int x = xa; x < xb; ++x) {
          if (row[x] != kEmptyKey) {
            any = true;
            break;
          }
        }
      }
      if (any) buffer.tiles.push_back(static_cast<std::uint32_t>(ty * tiles_x + tx));
    }
  }
}

}  // namespace bsr::detail
