// Stage 4b: the layer behind the cut. What the clip polygon shows behind the plane: for each
// permeable substance, its nearest surface behind the plane where its nearest surface overall
// was cut away (stages.hpp, "Stage 4b").
#include <algorithm>
#include <cassert>
#include <cmath>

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

void find_cut_need(const ClipRaster& clip, const CutOpen& open, const SubstanceBuffer& front,
                   int width, int height, CutNeed& out, int threads) {
  assert(width > 0 && height > 0 && open.open.size() == clip.depth_mm.size());
  out.blocks_x = (width + kCutBlock - 1) / kCutBlock;
  out.blocks_y = (height + kCutBlock - 1) / kCutBlock;
  out.blocks.assign(static_cast<std::size_t>(out.blocks_x) * out.blocks_y, 0);
  out.x0 = out.y0 = out.x1 = out.y1 = 0;
  if (!clip.active || !open.any) return;
  const int xa = std::max(front.x0, clip.x0), xb = std::min(front.x0 + front.w, clip.x0 + clip.w);
  const int ya = std::max(front.y0, clip.y0), yb = std::min(front.y0 + front.h, clip.y0 + clip.h);
  if (xb <= xa || yb <= ya) return;
  int x0 = width, y0 = height, x1 = 0, y1 = 0;
  const int by0 = ya / kCutBlock, by1 = (yb - 1) / kCutBlock;
  // One block row per iteration: each marks only its own row of blocks.
#pragma omp parallel for num_threads(threads) reduction(min : x0, y0) reduction(max : x1, y1)
  for (int by = by0; by <= by1; ++by) {
    std::uint8_t* row = out.blocks.data() + static_cast<std::size_t>(by) * out.blocks_x;
    for (int y = std::max(ya, by * kCutBlock); y < std::min(yb, (by + 1) * kCutBlock); ++y) {
      const std::size_t c = static_cast<std::size_t>(y - clip.y0) * clip.w - clip.x0;
      const std::size_t f = static_cast<std::size_t>(y - front.y0) * front.w - front.x0;
      for (int x = xa; x < xb; ++x) {
        if (open.open[c + x] == 0) continue;
        const std::uint64_t key = front.key[f + x];
        if (key == kEmptyKey) continue;
        // Its front lies in front of the plane: removed, so what is behind must be found.
        if (!(from_ordered_bits(static_cast<std::uint32_t>(key >> 32)) < clip.depth_mm[c + x])) {
          continue;
        }
        row[x / kCutBlock] = 1;
        x0 = std::min(x0, x);
        x1 = std::max(x1, x + 1);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y + 1);
      }
    }
  }
  if (x1 > x0 && y1 > y0) {
    out.x0 = x0;
    out.y0 = y0;
    out.x1 = x1;
    out.y1 = y1;
  }
}

void build_behind_cut(const BehindCutInputs& in, SubstanceBuffer& behind, int threads) {
  assert(in.set && in.substance && in.light && in.vt && in.facing && in.projected &&
         in.chunk_counts && in.runs && in.footprint && in.clip && in.need && in.front &&
         in.scratch);
  const ClipRaster& clip = *in.clip;
  const SubstanceBuffer& front = *in.front;
  assert(clip.active);
  behind.tiles.clear();  // compositing reads the front buffer's tiles: behind covers a subset
  // need's rectangle lies inside both the front buffer's and the clip raster's.
  const CutNeed& need = *in.need;
  const int x0 = need.x0, y0 = need.y0;
  behind.x0 = x0;
  behind.y0 = y0;
  behind.w = std::max(0, need.x1 - need.x0);
  behind.h = std::max(0, need.y1 - need.y0);
  const std::size_t area = static_cast<std::size_t>(behind.w) * behind.h;
  resize_buffer(behind.key, area);
  resize_buffer(behind.shade, area);
  if (area == 0) return;

  // The front key where it already lies at or behind the plane: the front buffer holds each
  // pixel's minimum over all the substance's footprints, so no voxel behind the plane can be
  // nearer there, and the splat's occlusion test rejects every voxel that touches only such
  // pixels. The same outside the polygon (NaN), where compositing never reads the layer. Where
  // the front lies in front of the plane the layer starts empty.
  const int w = behind.w, h = behind.h;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int y = 0; y < h; ++y) {
    const std::uint64_t* fk =
        front.key.data() + static_cast<std::size_t>(y + y0 - front.y0) * front.w + (x0 - front.x0);
    const float* fs = front.shade.data() + static_cast<std::size_t>(y + y0 - front.y0) * front.w +
                      (x0 - front.x0);
    const float* plane =
        clip.depth_mm.data() + static_cast<std::size_t>(y + y0 - clip.y0) * clip.w + (x0 - clip.x0);
    std::uint64_t* bk = behind.key.data() + static_cast<std::size_t>(y) * w;
    float* bs = behind.shade.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const bool kept = fk[x] != kEmptyKey &&
                        !(from_ordered_bits(static_cast<std::uint32_t>(fk[x] >> 32)) < plane[x]);
      bk[x] = kept ? fk[x] : kEmptyKey;
      bs[x] = kept ? fs[x] : 0.0f;  // an empty front pixel's shade was never written
    }
  }
  splat_behind_cut(*in.set, in.splat, *in.projected, *in.chunk_counts, *in.runs, in.chunk, *in.vt,
                   *in.footprint, clip, *in.need, behind, *in.scratch, threads);

  // Eq. 8 for the pixels the splat won (their key differs from the front's), exactly as
  // shade_buffer() computes it (shading_stage.cpp).
  const float* const cos_of = in.facing->data();
  const std::uint16_t* codes = in.set->normal.data();
  const double front_mm = in.vt->front_mm;
  const Substance& substance = *in.substance;
  const Light& light = *in.light;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int y = 0; y < h; ++y) {
    const std::uint64_t* fk =
        front.key.data() + static_cast<std::size_t>(y + y0 - front.y0) * front.w + (x0 - front.x0);
    const std::uint64_t* bk = behind.key.data() + static_cast<std::size_t>(y) * w;
    float* bs = behind.shade.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const std::uint64_t key = bk[x];
      if (key == kEmptyKey || key == fk[x]) continue;
      const auto index = static_cast<std::uint32_t>(key & 0xFFFFFFFFu);
      const float depth = from_ordered_bits(static_cast<std::uint32_t>(key >> 32));
      bs[x] =
          shade_eq8(substance, light, cos_of[codes[index]], static_cast<double>(depth) - front_mm);
    }
  }
}

}  // namespace bsr::detail
