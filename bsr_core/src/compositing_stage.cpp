// Stage 5: front-to-back compositing across the substance buffers, with the clip polygon.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "bsr/shading.hpp"
#include "internal/stages.hpp"

namespace bsr::detail {

namespace {

struct Entry {
  std::uint32_t depth_bits;  // ordered float bits of the depth
  std::uint32_t substance;
  std::uint32_t index;  // into the substance's surface list
  float shade;
};

// The clip polygon at one pixel.
struct ClipPixel {
  bool in = false;          // inside the polygon
  std::uint32_t bits = 0;   // ordered bits of the plane's depth (0 outside: nothing lies before it)
  float depth = 0.0f;       // the plane's depth, mm
  std::int64_t voxel = -1;  // the voxel the plane passes through, -1 outside the grid
  std::int32_t cut = -1;    // the substance painted on the cut, if any
};

inline bool before(const Entry& a, const Entry& b) {
  return a.depth_bits < b.depth_bits || (a.depth_bits == b.depth_bits && a.substance < b.substance);
}

}  // namespace

void composite(const CompositeInputs& in, Frame& frame, int threads) {
  assert(in.volume && in.substances && in.surfaces && in.buffers && in.vt && in.clip);
  const ViewTransform& vt = *in.vt;
  const int width = vt.width, height = vt.height;
  const std::size_t npx = static_cast<std::size_t>(width) * height;
  // The background tiles the last composite left in the frame hold their bits still where
  // the frame's size (it is the last composite's), the background and the choice of normals
  // are the same.
  CompositeKept unkept;
  CompositeKept& kept = in.kept ? *in.kept : unkept;
  if (kept.background != in.background || kept.normals != in.output_normals ||
      frame.width != width || frame.height != height) {
    kept.background = in.background;
    kept.normals = in.output_normals;
    kept.background_tiles.clear();
  }
  frame.width = width;
  frame.height = height;
  frame.rgba.resize(npx * 4);
  frame.depth_mm.resize(npx);
  frame.substance.resize(npx);
  frame.voxel.resize(npx);
  if (in.output_normals) {
    frame.normal.resize(npx);
  } else {
    frame.normal.clear();
  }

  const auto& subs = *in.substances;
  const auto& bufs = *in.buffers;
  const auto& surfaces = *in.surfaces;
  const int tiles_x = (width + kTileSize - 1) / kTileSize;
  const int tiles_y = (height + kTileSize - 1) / kTileSize;
  const std::size_t ntiles = static_cast<std::size_t>(tiles_x) * tiles_y;
  kept.background_tiles.resize(ntiles, 0);
  std::uint8_t* const background_tile = kept.background_tiles.data();

  // Per tile, the visible substances with coverage there, in substance order. Substances
  // that cannot contribute (hidden, fully transparent) are left out here, once per frame.
  std::vector<std::vector<std::uint32_t>> tile_lists(ntiles);
  for (std::size_t s = 0; s < subs.size(); ++s) {
    if (!subs[s].visible || subs[s].opacity <= 0.0f) continue;
    for (std::uint32_t t : bufs[s].tiles) tile_lists[t].push_back(static_cast<std::uint32_t>(s));
  }

  const ClipRaster& clip = *in.clip;
  const std::int64_t nx = in.volume->dims[0], ny = in.volume->dims[1];
  const std::uint16_t* labels = in.volume->labels.data();
  const auto& lut = *in.label_to_substance;
  const bool has_intensity = in.volume->has_intensity();
  const float* intensity = has_intensity ? in.volume->intensity.data() : nullptr;
  const float imin = in.intensity_min, iscale = in.intensity_scale;
  const bool paint_colour = in.clip_paint && in.clip_paint->paint == ClipPaint::Colour;
  const glm::vec3 clip_colour = in.clip_paint ? in.clip_paint->colour : glm::vec3(1.0f);
  const glm::vec3 forward = view_forward(vt);
  const glm::vec3 bg = in.background;

  // Per substance what compositing reads, gathered once per frame: buffer pointers and the
  // premultiplied alpha * colour of eq. 9.
  struct Layer {
    const std::uint64_t* key;
    const float* shade;
    int x0, y0, w, h;
    // Its layer behind the cut, laid out like the front buffer (cut_stage.cpp builds it over
    // the front's rectangle), or null.
    const std::uint64_t* behind_key;
    const float* behind_shade;
    glm::vec3 alpha_colour;
    float alpha;
    bool permeable;
    bool saturates;  // alone it saturates a pixel: nothing behind it shows
  };
  std::vector<Layer> layers(subs.size());
  std::size_t longest = 0;
  for (std::size_t s = 0; s < subs.size(); ++s) {
    const SubstanceBuffer& b = bufs[s];
    const SubstanceBuffer* l = in.behind ? (*in.behind)[s] : nullptr;
    assert(!l || (l->x0 == b.x0 && l->y0 == b.y0 && l->w == b.w && l->h == b.h));
    layers[s] = {b.key.data(),
                 b.shade.data(),
                 b.x0,
                 b.y0,
                 b.w,
                 b.h,
                 l ? l->key.data() : nullptr,
                 l ? l->shade.data() : nullptr,
                 subs[s].opacity * subs[s].colour,
                 subs[s].opacity,
                 subs[s].permeable,
                 1.0f - subs[s].opacity < kSaturated};
  }
  for (const auto& l : tile_lists) longest = std::max(longest, l.size());
  // Whether the cut through any substance compositing may paint there saturates the pixel
  // alone (paint_cut() below paints a visible permeable substance with opacity > 0).
  bool cuts_saturate = true;
  for (std::size_t s = 0; s < subs.size(); ++s) {
    if (subs[s].visible && subs[s].permeable && subs[s].opacity > 0.0f && !layers[s].saturates) {
      cuts_saturate = false;
    }
  }

  // The clip polygon at pixel (x, y): the plane's depth, the voxel it passes through, and the
  // substance whose cut is painted there (visible, permeable, not transparent).
  const auto clip_at = [&](int x, int y) {
    ClipPixel c;
    if (clip.active && x >= clip.x0 && y >= clip.y0 && x < clip.x0 + clip.w &&
        y < clip.y0 + clip.h) {
      const std::size_t o = static_cast<std::size_t>(y - clip.y0) * clip.w + (x - clip.x0);
      const float d = clip.depth_mm[o];
      if (!std::isnan(d)) {
        c.in = true;
        c.depth = d;
        c.bits = ordered_bits(d);
        c.voxel = clip.voxel[o];
        if (c.voxel >= 0) {
          const std::uint16_t s = lut[labels[c.voxel]];
          if (s != kNoSubstanceIndex && subs[s].visible && subs[s].permeable &&
              subs[s].opacity > 0.0f) {
            c.cut = s;
          }
        }
      }
    }
    return c;
  };
  // The colour painted on the cut through substance c.cut (c.cut >= 0).
  const auto cut_colour = [&](const ClipPixel& c) {
    const Substance& cs = subs[static_cast<std::size_t>(c.cut)];
    if (paint_colour) return clip_colour;
    if (has_intensity) {
      const float norm = (intensity[c.voxel] - imin) * iscale;
      return glm::vec3(apply_window(norm, cs.center, cs.window));
    }
    return cs.colour;  // label-only: no I(p) to show, the substance's own colour
  };

  // NOLINTBEGIN(bugprone-incorrect-roundings): round to nearest by truncating v + 0.5 (the
  // values are non-negative), no libm call.
  const auto to_byte = [](float v) {
    return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
  };
  // NOLINTEND(bugprone-incorrect-roundings)
  // A pixel nothing covers: write_colour's bytes for no colour and no opacity.
  std::array<std::uint8_t, 4> empty_rgba{};
  for (int c = 0; c < 3; ++c) {
    empty_rgba[static_cast<std::size_t>(c)] = to_byte(glm::vec3(0.0f)[c] + (1.0f - 0.0f) * bg[c]);
  }
  empty_rgba[3] = to_byte(0.0f);

#pragma omp parallel num_threads(threads)
  {
    std::vector<Entry> entry_store(longest + 1);
    Entry* const entries = entry_store.data();
    // A tile's nearest key and its substance per pixel (the nearest-only path).
    std::vector<std::uint64_t> near_key(static_cast<std::size_t>(kTileSize) * kTileSize);
    std::vector<std::uint32_t> near_sub(near_key.size());
    // The nearest-with-the-cut path: each tile pixel's cut and its nearest entry's shade.
    std::vector<ClipPixel> near_clip(clip.active ? near_key.size() : 0);
    std::vector<float> near_shade(near_clip.size());
    // Its plane's depth bits, apart for the layer loops: 0 outside the polygon, where no
    // entry lies in front of the plane (no real depth has ordered bits 0).
    std::vector<std::uint32_t> near_bits(near_clip.size());
    // Per tile row, the columns [lo, hi) that may need a permeable substance's entry: those
    // outside the polygon or where the cut paints nothing (see composite_nearest).
    std::vector<int> need_lo(clip.active ? kTileSize : 0), need_hi(need_lo.size());
// Static: each thread takes a contiguous run of tiles (measured 2.4x faster than handing
// out single tiles dynamically at 512x512 on two threads).
#pragma omp for schedule(static)
    for (std::size_t t = 0; t < ntiles; ++t) {
      const int tx = static_cast<int>(t % tiles_x), ty = static_cast<int>(t / tiles_x);
      const std::uint32_t* list = tile_lists[t].data();
      const std::size_t list_size = tile_lists[t].size();
      const int tile_x0 = tx * kTileSize, tile_x1 = std::min(width, (tx + 1) * kTileSize);
      const int tile_y0 = ty * kTileSize, tile_y1 = std::min(height, (ty + 1) * kTileSize);
      // Where every substance present saturates a pixel alone and the clip polygon is
      // absent, the front-to-back loop below stops at the nearest entry, so that entry is
      // all it needs: a minimum instead of gathering and sorting every layer (the default
      // scene, all opaque, is composited this way).
      const bool clip_here = clip.active && tile_x1 > clip.x0 && tile_x0 < clip.x0 + clip.w &&
                             tile_y1 > clip.y0 && tile_y0 < clip.y0 + clip.h;
      bool all_saturate = true;
      for (std::size_t li = 0; li < list_size; ++li) {
        all_saturate = all_saturate && layers[list[li]].saturates;
      }
      const bool nearest_only = !clip_here && all_saturate;
      // With the clip here, the loop below still stops at the first thing it composites when
      // every substance present and every cut it may paint saturate alone: the nearest entry
      // the cut leaves (a permeable substance's from its layer behind the cut, at or behind the
      // plane), or the cut itself where it lies nearer or at the same depth. The frog's plane
      // drag is composited this way.
      const bool nearest_cut = clip_here && all_saturate && cuts_saturate;
      // The colour and alpha at pixel p, composited over the background.
      const auto write_colour = [&](std::size_t p, const glm::vec3& colour, float opacity) {
        const glm::vec3 out = colour + (1.0f - opacity) * bg;
        for (int c = 0; c < 3; ++c) frame.rgba[p * 4 + c] = to_byte(out[c]);
        frame.rgba[p * 4 + 3] = to_byte(opacity);
      };
      // The loop below for one saturating entry, without its general machinery: the same
      // expressions, so the same bits. Cut: the clip is here (nearest_cut).
      const auto composite_nearest = [&]<bool Cut>() {
        if constexpr (Cut) {
          // Where the cut paints a substance (c.cut >= 0) no permeable substance's entry can
          // show: inside the polygon each is removed in front of the plane, so what is left
          // of it lies at or behind the plane, where the cut, painted first and saturating
          // alone (cuts_saturate), hides it. Only a non-permeable entry in front of the plane
          // shows there. So the permeable layers are read only over each row's span of the
          // other pixels, the same bits with less of the layers read: on the frog's coronal
          // drag the plane passes through tissue over most of the cut.
          for (int y = tile_y0; y < tile_y1; ++y) {
            int lo = tile_x1, hi = tile_x0;
            for (int x = tile_x0; x < tile_x1; ++x) {
              const std::size_t t0 =
                  static_cast<std::size_t>(y - tile_y0) * kTileSize + (x - tile_x0);
              near_clip[t0] = clip_at(x, y);
              near_bits[t0] = near_clip[t0].bits;  // 0 outside the polygon
              if (near_clip[t0].cut < 0) {
                lo = std::min(lo, x);
                hi = x + 1;
              }
            }
            need_lo[static_cast<std::size_t>(y - tile_y0)] = lo;
            need_hi[static_cast<std::size_t>(y - tile_y0)] = hi;
          }
        }
        // Layer by layer over the rows the layer covers, in substance order with a strict
        // comparison: the same tie-break as before(), and no per-pixel bounds tests.
        std::fill(near_key.begin(), near_key.end(), kEmptyKey);
        for (std::size_t li = 0; li < list_size; ++li) {
          const std::uint32_t s = list[li];
          const Layer& b = layers[s];
          const int xa = std::max(tile_x0, b.x0), xb = std::min(tile_x1, b.x0 + b.w);
          const int ya = std::max(tile_y0, b.y0), yb = std::min(tile_y1, b.y0 + b.h);
          for (int y = ya; y < yb; ++y) {
            const std::ptrdiff_t brow = static_cast<std::ptrdiff_t>(y - b.y0) * b.w - b.x0;
            const std::uint64_t* row = b.key + brow;
            const std::ptrdiff_t t0 =
                static_cast<std::ptrdiff_t>(y - tile_y0) * kTileSize - tile_x0;
            std::uint64_t* nk = near_key.data() + t0;
            std::uint32_t* ns = near_sub.data() + t0;
            if constexpr (!Cut) {
              for (int x = xa; x < xb; ++x) {
                const bool nearer = (row[x] >> 32) < (nk[x] >> 32);
                nk[x] = nearer ? row[x] : nk[x];
                ns[x] = nearer ? s : ns[x];
              }
            } else {
              const float* shade_row = b.shade + brow;
              const std::uint32_t* cb = near_bits.data() + t0;
              float* nsh = near_shade.data() + t0;
              // The nearer of the entry and what the tile holds, in substance order.
              const auto take = [&](int x, std::uint64_t key, float shade) {
                const bool nearer = (key >> 32) < (nk[x] >> 32);
                nk[x] = nearer ? key : nk[x];
                ns[x] = nearer ? s : ns[x];
                nsh[x] = nearer ? shade : nsh[x];
              };
              // Inside the cut (bits non-zero) a permeable substance's entry comes from its
              // layer behind the cut, if it has one, and is removed where it lies in front of
              // the plane.
              if (!b.permeable) {
                for (int x = xa; x < xb; ++x) take(x, row[x], shade_row[x]);
              } else {
                const std::uint64_t* lk = b.behind_key ? b.behind_key + brow : row;
                const float* ls = b.behind_shade ? b.behind_shade + brow : shade_row;
                const auto tr = static_cast<std::size_t>(y - tile_y0);
                const int na = std::max(xa, need_lo[tr]), nb = std::min(xb, need_hi[tr]);
                for (int x = na; x < nb; ++x) {
                  const bool in_polygon = cb[x] != 0;
                  std::uint64_t key = in_polygon ? lk[x] : row[x];
                  const float shade = in_polygon ? ls[x] : shade_row[x];
                  key = static_cast<std::uint32_t>(key >> 32) < cb[x] ? kEmptyKey : key;
                  take(x, key, shade);
                }
              }
            }
          }
        }
        // The front voxels' grid positions are read below at random: ask for all of the
        // tile's at once, so that their cache misses overlap instead of one per pixel.
        for (std::size_t k = 0; k < near_key.size(); ++k) {
          if (near_key[k] == kEmptyKey) continue;
          __builtin_prefetch(surfaces[near_sub[k]].pos.data() + (near_key[k] & 0xFFFFFFFFu));
        }
        for (int y = tile_y0; y < tile_y1; ++y) {
          for (int x = tile_x0; x < tile_x1; ++x) {
            const std::size_t t0 =
                static_cast<std::size_t>(y - tile_y0) * kTileSize + (x - tile_x0);
            const std::size_t p = static_cast<std::size_t>(y) * width + x;
            const std::uint64_t best = near_key[t0];
            glm::vec3 colour(0.0f);
            float opacity = 0.0f;
            float depth = std::numeric_limits<float>::infinity();
            std::int32_t sub = Frame::kNoSubstance;
            std::int64_t voxel = Frame::kNoVoxel;
            glm::vec3 normal(0.0f);
            bool cut_first = false;
            if constexpr (Cut) {
              // The cut is painted before an entry at the plane's depth or behind it.
              const ClipPixel& cp = near_clip[t0];
              cut_first = cp.cut >= 0 &&
                          (best == kEmptyKey || static_cast<std::uint32_t>(best >> 32) >= cp.bits);
              if (cut_first) {
                const float a = subs[static_cast<std::size_t>(cp.cut)].opacity * (1.0f - opacity);
                colour += a * cut_colour(cp);
                opacity += a;
                depth = cp.depth;
                sub = cp.cut;
                voxel = cp.voxel;
                normal = clip.normal_world;
              }
            }
            if (!cut_first && best != kEmptyKey) {
              const std::uint32_t s = near_sub[t0];
              const auto index = static_cast<std::uint32_t>(best & 0xFFFFFFFFu);
              const Layer& b = layers[s];
              float shade;
              if constexpr (Cut) {
                shade = near_shade[t0];
              } else {
                shade = b.shade[static_cast<std::size_t>(y - b.y0) * b.w + (x - b.x0)];
              }
              colour += (1.0f * shade) * b.alpha_colour;
              opacity += 1.0f * b.alpha;
              depth = from_ordered_bits(static_cast<std::uint32_t>(best >> 32));
              sub = static_cast<std::int32_t>(s);
              const SurfaceSet& set = surfaces[s];
              const VoxelPos& at = set.pos[index];
              voxel = at.x +
                      nx * (static_cast<std::int64_t>(at.y) + ny * static_cast<std::int64_t>(at.z));
              if (in.output_normals) {
                normal = set.unit_normal[index];
                if (glm::dot(normal, forward) > 0.0f) normal = -normal;
              }
            }
            write_colour(p, colour, opacity);
            frame.depth_mm[p] = depth;
            frame.substance[p] = sub;
            frame.voxel[p] = voxel;
            if (in.output_normals) frame.normal[p] = normal;
          }
        }
      };
      // A tile no visible substance covers is written without the loops below: most of the
      // frame where the data fills little of it, as the frog does at its bounding sphere's
      // zoom (204 of 256 tiles empty at 512x512). With no clip raster here it is background
      // whole, and one that was background already is not written again (CompositeKept).
      const bool was_background = background_tile[t] != 0;
      background_tile[t] = 0;  // the paths after the first write other bits
      if (list_size == 0 && !clip_here) {
        background_tile[t] = 1;
        if (was_background) continue;
        for (int y = tile_y0; y < tile_y1; ++y) {
          const std::size_t row = static_cast<std::size_t>(y) * width;
          const auto n = static_cast<std::size_t>(tile_x1 - tile_x0);
          for (std::size_t k = 0; k < n; ++k) {
            std::memcpy(&frame.rgba[(row + tile_x0 + k) * 4], empty_rgba.data(), 4);
          }
          std::fill_n(frame.depth_mm.begin() + static_cast<std::ptrdiff_t>(row + tile_x0), n,
                      std::numeric_limits<float>::infinity());
          std::fill_n(frame.substance.begin() + static_cast<std::ptrdiff_t>(row + tile_x0), n,
                      Frame::kNoSubstance);
          std::fill_n(frame.voxel.begin() + static_cast<std::ptrdiff_t>(row + tile_x0), n,
                      Frame::kNoVoxel);
          if (in.output_normals) {
            std::fill_n(frame.normal.begin() + static_cast<std::ptrdiff_t>(row + tile_x0), n,
                        glm::vec3(0.0f));
          }
        }
        continue;
      }
      // With the clip raster here: the background, or the cut where the plane passes through
      // a substance it paints (a voxel whose substance's footprints the trim wore away here),
      // as the loops below give them with no entry.
      if (list_size == 0) {
        for (int y = tile_y0; y < tile_y1; ++y) {
          const std::size_t row = static_cast<std::size_t>(y) * width;
          for (int x = tile_x0; x < tile_x1; ++x) {
            const std::size_t p = row + x;
            const ClipPixel cp = clip_at(x, y);
            if (cp.cut < 0) {
              std::memcpy(&frame.rgba[p * 4], empty_rgba.data(), 4);
              frame.depth_mm[p] = std::numeric_limits<float>::infinity();
              frame.substance[p] = Frame::kNoSubstance;
              frame.voxel[p] = Frame::kNoVoxel;
              if (in.output_normals) frame.normal[p] = glm::vec3(0.0f);
              continue;
            }
            glm::vec3 colour(0.0f);
            float opacity = 0.0f;
            const float a = subs[static_cast<std::size_t>(cp.cut)].opacity * (1.0f - opacity);
            colour += a * cut_colour(cp);
            opacity += a;
            write_colour(p, colour, opacity);
            frame.depth_mm[p] = cp.depth;
            frame.substance[p] = cp.cut;
            frame.voxel[p] = cp.voxel;
            if (in.output_normals) frame.normal[p] = clip.normal_world;
          }
        }
        continue;
      }
      if (nearest_only) {
        composite_nearest.template operator()<false>();
        continue;
      }
      if (nearest_cut) {
        composite_nearest.template operator()<true>();
        continue;
      }
      for (int y = tile_y0; y < tile_y1; ++y) {
        for (int x = tile_x0; x < tile_x1; ++x) {
          const ClipPixel cp = clip_at(x, y);
          const bool in_clip = cp.in;
          const std::uint32_t clip_bits = cp.bits;

          // Inside the cut a permeable substance's entry comes from its layer behind the cut
          // where one was built: its nearest voxel at or behind the plane (cut_stage.cpp).
          std::size_t count = 0;
          for (std::size_t li = 0; li < list_size; ++li) {
            const std::uint32_t s = list[li];
            const Layer& b = layers[s];
            const int lx = x - b.x0, ly = y - b.y0;
            if (static_cast<unsigned>(lx) >= static_cast<unsigned>(b.w) ||
                static_cast<unsigned>(ly) >= static_cast<unsigned>(b.h)) {
              continue;
            }
            const std::size_t o = static_cast<std::size_t>(ly) * b.w + lx;
            const bool from_layer = in_clip && b.permeable && b.behind_key != nullptr;
            const std::uint64_t key = from_layer ? b.behind_key[o] : b.key[o];
            const float shade = from_layer ? b.behind_shade[o] : b.shade[o];
            if (key == kEmptyKey) continue;
            entries[count++] = {static_cast<std::uint32_t>(key >> 32), s,
                                static_cast<std::uint32_t>(key & 0xFFFFFFFFu), shade};
          }
          // Few substances meet at a pixel: insertion sort, FTB by depth then substance.
          for (std::size_t i = 1; i < count; ++i) {
            const Entry e = entries[i];
            std::size_t j = i;
            while (j > 0 && before(e, entries[j - 1])) {
              entries[j] = entries[j - 1];
              --j;
            }
            entries[j] = e;
          }

          // Eqs. 9-10, front to back. Eq. 9 as printed omits alpha; with it a transparent
          // substance would still add its full colour, so the colour term carries alpha as
          // in ray casting ("identical to those used by ray casting methods").
          glm::vec3 colour(0.0f);
          float opacity = 0.0f;
          bool have_front = false;
          float front_depth = std::numeric_limits<float>::infinity();
          std::int32_t front_sub = Frame::kNoSubstance;
          std::int64_t front_voxel = Frame::kNoVoxel;
          glm::vec3 front_normal(0.0f);
          bool clip_done = !in_clip;
          auto paint_cut = [&]() {
            clip_done = true;
            if (cp.cut < 0) return;
            const float a = subs[static_cast<std::size_t>(cp.cut)].opacity * (1.0f - opacity);
            colour += a * cut_colour(cp);
            opacity += a;
            if (!have_front) {
              have_front = true;
              front_depth = cp.depth;
              front_sub = cp.cut;
              front_voxel = cp.voxel;
              front_normal = clip.normal_world;
            }
          };
          for (std::size_t ei = 0; ei < count; ++ei) {
            const Entry& e = entries[ei];
            if (!clip_done && e.depth_bits >= clip_bits) {
              paint_cut();
              if (1.0f - opacity < kSaturated) break;
            }
            const Layer& s = layers[e.substance];
            // Between the plane and the viewer, permeable substances are removed.
            if (in_clip && e.depth_bits < clip_bits && s.permeable) continue;
            const float transmit = 1.0f - opacity;
            colour += (transmit * e.shade) * s.alpha_colour;
            opacity += transmit * s.alpha;
            if (!have_front) {
              have_front = true;
              front_depth = from_ordered_bits(e.depth_bits);
              front_sub = static_cast<std::int32_t>(e.substance);
              const SurfaceSet& set = surfaces[e.substance];
              const VoxelPos& at = set.pos[e.index];
              front_voxel = at.x + nx * (static_cast<std::int64_t>(at.y) +
                                         ny * static_cast<std::int64_t>(at.z));
              if (in.output_normals) {
                glm::vec3 n = set.unit_normal[e.index];
                if (glm::dot(n, forward) > 0.0f) n = -n;
                front_normal = n;
              }
            }
            if (1.0f - opacity < kSaturated) break;
          }
          if (!clip_done && 1.0f - opacity >= kSaturated) paint_cut();

          const std::size_t p = static_cast<std::size_t>(y) * width + x;
          write_colour(p, colour, opacity);
          frame.depth_mm[p] = front_depth;
          frame.substance[p] = front_sub;
          frame.voxel[p] = front_voxel;
          if (in.output_normals) frame.normal[p] = front_normal;
        }
      }
    }
  }
}

}  // namespace bsr::detail
