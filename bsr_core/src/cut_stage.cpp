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

}  // namespace bsr::detail
