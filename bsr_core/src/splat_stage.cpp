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

void splat_voxels(const SurfaceSet& set, const SplatOptions& options,
                  const std::vector<ProjectedVoxel>& projected,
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

  const bool surface = options.surface;
  const glm::dvec3 ex0(-pl0.x, pl0.y, pl0.z), ex1(-pl1.x, pl1.y, pl1.z), ex2(-pl2.x, pl2.y, pl2.z);
  const std::uint8_t back0 = vt.back_face[0], back1 = vt.back_face[1], back2 = vt.back_face[2];
  const double r = vt.pixel_mm;
  const double margin_mm = options.margin_px * r;
  const glm::mat3 to_view(vt.rotation);
  const glm::mat3 to_grid(vt.grid_from_world);
  const glm::vec3 spacing(vt.spacing);
  assert(!surface || options.normal_lut != nullptr);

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
      // The voxel's surface plane in view space: n . x <= delta (x in mm from the centre).
      glm::vec3 nv(0.0f);
      double delta = 0.0;
      std::uint8_t faces = 0;
      if (surface) {
        const glm::vec3 nw = options.normal_lut[set.normal[pv.index]];
        nv = to_view * nw;
        const glm::vec3 ng = to_grid * nw;
        const double width = std::abs(ng.x) * spacing.x + std::abs(ng.y) * spacing.y +
                             std::abs(ng.z) * spacing.z;
        delta = set.offset[pv.index] * (1.0 / 254.0) * width;
        faces = set.faces[pv.index];
      }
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
          if (surface) {
            // Where the ray leaves the box, and through which face.
            double exit = ex0.x + ex0.y * du + ex0.z * dv;
            std::uint8_t back = back0;
            if (planes > 1) {
              const double e1 = ex1.x + ex1.y * du + ex1.z * dv;
              if (e1 < exit) {
                exit = e1;
                back = back1;
              }
            }
            if (planes > 2) {
              const double e2 = ex2.x + ex2.y * du + ex2.z * dv;
              if (e2 < exit) {
                exit = e2;
                back = back2;
              }
            }
            exit = std::clamp(exit, dw, half_depth);
            const double a = (nv.x * du + nv.y * dv) * r;
            bool outside;  // the ray misses the surface's inside within this box
            double enter = dw;
            if (nv.z < -1e-6f) {
              enter = (delta - a) / nv.z;
              outside = (delta + margin_mm - a) / nv.z > exit;
            } else if (nv.z > 1e-6f) {
              outside = (delta + margin_mm - a) / nv.z < dw;
            } else {
              outside = a > delta + margin_mm;
            }
            // Dropped only where the ray then leaves the substance (an open face): behind a
            // closed face the same substance continues, possibly in a voxel never projected.
            if (outside && (faces & back) != 0) continue;
            dw = std::clamp(enter, dw, exit);
          }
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
