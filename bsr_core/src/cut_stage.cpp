// Stage 4b: the layer behind the cut. What the clip polygon shows behind the plane: for each
// permeable substance, its nearest surface behind the plane where its nearest surface overall
// was cut away (stages.hpp, "Stage 4b").
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "bsr/shading.hpp"
#include "internal/stages.hpp"

namespace bsr::detail {

void find_cut_open(const Volume& volume, const ClipRaster& clip,
                   const std::vector<Substance>& substances,
                   const std::vector<std::uint16_t>& label_to_substance, CutOpen& out,
                   int threads) {
  assert(label_to_substance.size() == 65536);
  out.any = false;
  if (!clip.active) {
    out.open.clear();
    return;
  }
  std::vector<std::uint8_t> opaque_cut(substances.size(), 0);
  for (std::size_t s = 0; s < substances.size(); ++s) {
    opaque_cut[s] = cut_saturates(substances[s]) ? 1 : 0;
  }
  resize_buffer(out.open, clip.depth_mm.size());
  const std::uint16_t* labels = volume.labels.data();
  const std::uint16_t* lut = label_to_substance.data();
  const std::int64_t n = static_cast<std::int64_t>(clip.depth_mm.size());
  bool any = false;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(|| : any)
  for (std::int64_t o = 0; o < n; ++o) {
    bool open = false;
    if (!std::isnan(clip.depth_mm[o])) {
      const std::int64_t voxel = clip.voxel[o];
      const std::uint16_t s = voxel >= 0 ? lut[labels[voxel]] : kNoSubstanceIndex;
      open = s == kNoSubstanceIndex || opaque_cut[s] == 0;
    }
    out.open[o] = open ? 1 : 0;
    any = any || open;
  }
  out.any = any;
}

BehindCutResult build_behind_cut(const BehindCutInputs& in, BehindLayer& layer, int threads) {
  assert(in.set && in.substance && in.light && in.vt && in.projected && in.chunk_counts &&
         in.runs && in.footprint && in.clip && in.open && in.front && in.need && in.scratch);
  const ClipRaster& clip = *in.clip;
  const CutOpen& open = *in.open;
  const SubstanceBuffer& front = *in.front;
  CutNeed& need = *in.need;
  assert(clip.active && open.open.size() == clip.depth_mm.size());
  SubstanceBuffer& behind = layer.buffer;
  behind.tiles.clear();  // compositing reads the front buffer's tiles: behind covers a subset
  const std::size_t area = static_cast<std::size_t>(front.w) * front.h;
  const bool warm = in.warm && behind.x0 == front.x0 && behind.y0 == front.y0 &&
                    behind.w == front.w && behind.h == front.h && layer.valid.size() == area;
  if (!warm) {
    behind.x0 = front.x0;
    behind.y0 = front.y0;
    behind.w = front.w;
    behind.h = front.h;
    resize_buffer(behind.key, area);
    resize_buffer(behind.shade, area);
    resize_buffer(layer.plane, area);
    assign_buffer(layer.valid, area, std::uint8_t{0});
  }
  const ViewTransform& vt = *in.vt;
  need.blocks_x = (vt.width + kCutBlock - 1) / kCutBlock;
  need.blocks_y = (vt.height + kCutBlock - 1) / kCutBlock;
  const std::size_t nblocks = static_cast<std::size_t>(need.blocks_x) * need.blocks_y;
  assign_buffer(need.blocks, nblocks, std::uint8_t{0});
  assign_buffer(need.add_blocks, nblocks, std::uint8_t{0});
  need.x0 = need.y0 = need.x1 = need.y1 = 0;
  const PlaneDepth before = layer.last;
  layer.last = {clip.w00, clip.w_du, clip.w_dv};
  if (area == 0) return {};

  // Each pixel of the front's rectangle, classified for this plane (BehindLayer):
  //  - outside the polygon: never read;
  //  - the front empty, or at or behind the plane: the front key, exact for any plane here;
  //  - the cut opaque: never seen, not kept;
  //  - needed, and exact for the last plane, which lay no nearer: exact still if its key lies
  //    at or behind this plane (the voxels it may take shrank to those behind this plane, and
  //    the nearest of them is among them); where the last plane lay farther, the voxels
  //    between the two planes are added by the splat, its minimum then exact;
  //  - needed otherwise: found again from nothing.
  // `plane` then holds this frame's depth for the next build.
  const int bx = need.blocks_x;
  int x0 = vt.width, y0 = vt.height, x1 = 0, y1 = 0;
  bool needed = false;
  const int by0 = behind.y0 / kCutBlock, by1 = (behind.y0 + behind.h - 1) / kCutBlock;
  // One block row per iteration: each marks only its own row of blocks.
  // clang-format off
#pragma omp parallel for num_threads(threads) \
    reduction(min : x0, y0) reduction(max : x1, y1) reduction(|| : needed)
  // clang-format on
  for (int by = by0; by <= by1; ++by) {
    std::uint8_t* fresh_row = need.blocks.data() + static_cast<std::size_t>(by) * bx;
    std::uint8_t* add_row = need.add_blocks.data() + static_cast<std::size_t>(by) * bx;
    const int ya = std::max(behind.y0, by * kCutBlock);
    const int yb = std::min(behind.y0 + behind.h, (by + 1) * kCutBlock);
    for (int y = ya; y < yb; ++y) {
      const std::size_t row = static_cast<std::size_t>(y - behind.y0) * behind.w;
      std::uint64_t* key = behind.key.data() + row;
      float* shade = behind.shade.data() + row;
      std::uint8_t* valid = layer.valid.data() + row;
      float* plane = layer.plane.data() + row;
      const std::uint64_t* fk = front.key.data() + row;
      const float* fs = front.shade.data() + row;
      const bool clip_row = y >= clip.y0 && y < clip.y0 + clip.h;
      for (int i = 0; i < behind.w; ++i) {
        const int x = behind.x0 + i;
        float p = std::numeric_limits<float>::quiet_NaN();
        bool is_open = false;
        if (clip_row && x >= clip.x0 && x < clip.x0 + clip.w) {
          const std::size_t c = static_cast<std::size_t>(y - clip.y0) * clip.w + (x - clip.x0);
          p = clip.depth_mm[c];
          is_open = open.open[c] != 0;
        }
        const float last = plane[i];
        plane[i] = p;
        if (std::isnan(p)) {
          valid[i] = 0;
          continue;
        }
        if (fk[i] == kEmptyKey ||
            !(from_ordered_bits(static_cast<std::uint32_t>(fk[i] >> 32)) < p)) {
          key[i] = fk[i];
          shade[i] = fk[i] == kEmptyKey ? 0.0f : fs[i];
          valid[i] = 1;
          continue;
        }
        if (!is_open) {
          valid[i] = 0;
          continue;
        }
        needed = true;
        if (valid[i] != 0) {
          if (p < last) {
            add_row[x / kCutBlock] = 1;
          } else if (key[i] == kEmptyKey ||
                     !(from_ordered_bits(static_cast<std::uint32_t>(key[i] >> 32)) < p)) {
            continue;  // still exact: nothing to splat here
          } else {
            key[i] = kEmptyKey;
            fresh_row[x / kCutBlock] = 1;
          }
        } else {
          key[i] = kEmptyKey;
          valid[i] = 1;
          fresh_row[x / kCutBlock] = 1;
        }
        x0 = std::min(x0, x);
        x1 = std::max(x1, x + 1);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y + 1);
      }
    }
  }
  if (x1 <= x0 || y1 <= y0) return {needed, 0};
  need.x0 = x0;
  need.y0 = y0;
  need.x1 = x1;
  need.y1 = y1;
  splat_behind_cut(*in.set, in.splat, *in.projected, *in.chunk_counts, *in.runs, in.chunk, vt,
                   *in.footprint, clip, before, need, front, layer, *in.scratch, threads);
  BehindCutResult result{needed, 0};
  for (const std::uint32_t n : in.scratch->selected_counts) result.splatted += n;

  // Eq. 8 for the needed pixels of the blocks splatted, where the key is not the front's,
  // exactly as shade_pixels() computes it (shading_stage.cpp). A key kept from the last build
  // gets the same shade again.
  const glm::vec3 forward = view_forward(vt);
  const glm::vec3* normals = in.set->unit_normal.data();
  const double front_mm = vt.front_mm;
  const Eq8 eq8(*in.substance, *in.light);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int y = y0; y < y1; ++y) {
    const std::size_t row = static_cast<std::size_t>(y - behind.y0) * behind.w;
    const std::uint64_t* fk = front.key.data() + row;
    const std::uint64_t* bk = behind.key.data() + row;
    float* bs = behind.shade.data() + row;
    const std::size_t brow = static_cast<std::size_t>(y / kCutBlock) * bx;
    for (int x = x0; x < x1; ++x) {
      const std::size_t b = brow + static_cast<std::size_t>(x / kCutBlock);
      if (need.blocks[b] == 0 && need.add_blocks[b] == 0) continue;
      const int i = x - behind.x0;
      const std::uint64_t key = bk[i];
      // A valid pixel whose key is neither empty nor the front's is a needed one.
      if (layer.valid[static_cast<std::size_t>(y - behind.y0) * behind.w + i] == 0 ||
          key == kEmptyKey || key == fk[i]) {
        continue;
      }
      const auto index = static_cast<std::uint32_t>(key & 0xFFFFFFFFu);
      const float depth = from_ordered_bits(static_cast<std::uint32_t>(key >> 32));
      bs[i] = eq8(facing_of(normals[index], forward), static_cast<double>(depth) - front_mm);
    }
  }
  return result;
}

// The projected voxels that may change a needed pixel of the layer behind the cut, in their
// projection order (nearest slices first, which the occlusion test relies on), laid out in
// chunks like the projection's. A voxel is kept when it does not lie wholly in front of the
// plane and its footprint meets a block found from nothing (need.blocks), or meets a block
// where the plane came nearer (need.add_blocks) and does not lie wholly behind the last plane
// `before` there. Whole runs are dropped by their bounds first.
void select_behind_cut(const std::vector<ProjectedVoxel>& projected,
                       const std::vector<std::uint32_t>& chunk_counts,
                       const std::vector<ProjectedRun>& runs, std::size_t chunk,
                       const ViewTransform& vt, const FootprintTable& footprint,
                       const ClipRaster& clip, const PlaneDepth& before, const CutNeed& need,
                       BehindCutScratch& scratch, int threads) {
  const std::size_t chunks = chunk_counts.size();
  const std::size_t runs_per_chunk = chunk / kRunLength;
  std::vector<ProjectedVoxel>& out = scratch.selected;
  std::vector<std::uint32_t>& out_counts = scratch.selected_counts;
  // Grown only: the scratch serves substances of every size in turn, and growing it again
  // after a smaller one value-initialises the difference (measured 0.8 ms a clip move for the
  // phantom's skin).
  if (out.size() < projected.size()) out.resize(projected.size());
  out_counts.assign(chunks, 0);
  // Every phase's footprint lies within half_width + 1 pixels of its centre (FootprintTable).
  const float reach_u = static_cast<float>(footprint.half_width()) + 1.0f;
  const float reach_v = static_cast<float>(footprint.half_height()) + 1.0f;
  // The needed blocks grown by the footprint's reach, so that one look-up at a voxel's centre
  // pixel answers whether its footprint meets a needed block.
  const int bw = need.blocks_x, bh = need.blocks_y;
  const int grow_x = static_cast<int>(std::ceil(reach_u / kCutBlock));
  const int grow_y = static_cast<int>(std::ceil(reach_v / kCutBlock));
  // Only blocks in need's rectangle are marked (build_behind_cut clears the rest), so the grown
  // ones lie within its block range widened by the growth, [gx0, gx1] x [gy0, gy1]: the masks are
  // cleared and grown there only, and a voxel whose centre block lies outside is needed by none.
  const int nbx0 = need.x0 / kCutBlock, nbx1 = (need.x1 - 1) / kCutBlock;
  const int nby0 = need.y0 / kCutBlock, nby1 = (need.y1 - 1) / kCutBlock;
  const int gx0 = std::max(0, nbx0 - grow_x), gx1 = std::min(bw - 1, nbx1 + grow_x);
  const int gy0 = std::max(0, nby0 - grow_y), gy1 = std::min(bh - 1, nby1 + grow_y);
  const auto grow = [&](const std::vector<std::uint8_t>& blocks, std::vector<std::uint8_t>& grown) {
    std::vector<std::uint8_t>& rows = scratch.grown_rows;
    resize_buffer(rows, blocks.size());
    resize_buffer(grown, blocks.size());
    bool any = false;
    for (int by = gy0; by <= gy1; ++by) {
      const std::size_t row = static_cast<std::size_t>(by) * bw;
      std::fill(rows.begin() + static_cast<std::ptrdiff_t>(row + gx0),
                rows.begin() + static_cast<std::ptrdiff_t>(row + gx1 + 1), std::uint8_t{0});
      std::fill(grown.begin() + static_cast<std::ptrdiff_t>(row + gx0),
                grown.begin() + static_cast<std::ptrdiff_t>(row + gx1 + 1), std::uint8_t{0});
    }
    for (int by = nby0; by <= nby1; ++by) {
      const std::uint8_t* src = blocks.data() + static_cast<std::size_t>(by) * bw;
      std::uint8_t* dst = rows.data() + static_cast<std::size_t>(by) * bw;
      for (int bx = nbx0; bx <= nbx1; ++bx) {
        if (src[bx] == 0) continue;
        any = true;
        for (int g = std::max(0, bx - grow_x); g <= std::min(bw - 1, bx + grow_x); ++g) dst[g] = 1;
      }
    }
    if (!any) return false;
    for (int by = nby0; by <= nby1; ++by) {
      const std::uint8_t* src = rows.data() + static_cast<std::size_t>(by) * bw;
      for (int g = std::max(0, by - grow_y); g <= std::min(bh - 1, by + grow_y); ++g) {
        std::uint8_t* dst = grown.data() + static_cast<std::size_t>(g) * bw;
        for (int bx = gx0; bx <= gx1; ++bx) dst[bx] |= src[bx];
      }
    }
    return true;
  };
  const bool any_fresh = grow(need.blocks, scratch.grown);
  const bool any_add = grow(need.add_blocks, scratch.grown_add);
  const std::uint8_t* const fresh = scratch.grown.data();
  const std::uint8_t* const add = scratch.grown_add.data();
  const float half_depth = static_cast<float>(vt.half_depth_extent_mm);
  // The plane w = w00 + w_du u + w_dv v comes nearer under a footprint than at its centre by
  // at most |w_du| reach_u + |w_dv| reach_v; a millimetre more covers the floats' rounding.
  // The same bound, the other way, for the last plane.
  const auto w00 = static_cast<float>(clip.w00), du = static_cast<float>(clip.w_du),
             dv = static_cast<float>(clip.w_dv);
  const float slack = std::abs(du) * reach_u + std::abs(dv) * reach_v + 1.0f;
  const auto b00 = static_cast<float>(before.w00), bdu = static_cast<float>(before.w_du),
             bdv = static_cast<float>(before.w_dv);
  const float before_slack = std::abs(bdu) * reach_u + std::abs(bdv) * reach_v + 1.0f;
  const auto lo_u = static_cast<float>(need.x0), hi_u = static_cast<float>(need.x1);
  const auto lo_v = static_cast<float>(need.y0), hi_v = static_cast<float>(need.y1);
  // A screen position's block, clamped into the grown range (a position outside it lies
  // beyond every needed block's reach, and the run and voxel tests below first test that).
  const auto block_x = [&](float u) {
    return std::clamp(std::clamp(floor_to_int(u), 0, vt.width - 1) / kCutBlock, gx0, gx1);
  };
  const auto block_y = [&](float v) {
    return std::clamp(std::clamp(floor_to_int(v), 0, vt.height - 1) / kCutBlock, gy0, gy1);
  };
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    const ProjectedVoxel* src = projected.data() + c * chunk;
    ProjectedVoxel* dst = out.data() + c * chunk;
    std::uint32_t kept = 0;
    for (std::uint32_t r0 = 0; r0 < chunk_counts[c]; r0 += kRunLength) {
      // A run whose bounds miss the rectangle to splat, lie wholly in front of the plane (its
      // nearest point under the run's box), or meet no block that needs them is skipped whole.
      const ProjectedRun& run = runs[c * runs_per_chunk + r0 / kRunLength];
      if (run.u1 + reach_u < lo_u || run.u0 - reach_u > hi_u || run.v1 + reach_v < lo_v ||
          run.v0 - reach_v > hi_v) {
        continue;
      }
      const float plane_nearest =
          w00 + std::min(du * run.u0, du * run.u1) + std::min(dv * run.v0, dv * run.v1) - slack;
      if (run.w1 + half_depth < plane_nearest) continue;
      const float before_farthest = b00 + std::max(bdu * run.u0, bdu * run.u1) +
                                    std::max(bdv * run.v0, bdv * run.v1) + before_slack;
      const bool run_add = any_add && run.w0 - half_depth < before_farthest;
      bool run_needed = false;
      for (int by = block_y(run.v0); by <= block_y(run.v1) && !run_needed; ++by) {
        for (int bx = block_x(run.u0); bx <= block_x(run.u1); ++bx) {
          const std::size_t b = static_cast<std::size_t>(by) * bw + bx;
          run_needed = run_needed || (any_fresh && fresh[b] != 0) || (run_add && add[b] != 0);
        }
      }
      if (!run_needed) continue;
      const std::uint32_t r1 = std::min(chunk_counts[c], r0 + kRunLength);
      for (std::uint32_t i = r0; i < r1; ++i) {
        const ProjectedVoxel& pv = src[i];
        if (pv.w + half_depth < w00 + du * pv.u + dv * pv.v - slack) continue;
        if (pv.u + reach_u < lo_u || pv.u - reach_u > hi_u || pv.v + reach_v < lo_v ||
            pv.v - reach_v > hi_v) {
          continue;
        }
        const std::size_t b = static_cast<std::size_t>(block_y(pv.v)) * bw + block_x(pv.u);
        if (fresh[b] != 0 ||
            (add[b] != 0 && pv.w - half_depth < b00 + bdu * pv.u + bdv * pv.v + before_slack)) {
          dst[kept++] = pv;
        }
      }
    }
    out_counts[c] = kept;
  }
}

}  // namespace bsr::detail
