// Stage 3: splatting each projected voxel's footprint into its substance's z-buffer.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstring>

#include "internal/stages.hpp"
#include "internal/trim_refill.hpp"

namespace bsr::detail {

namespace {

struct SplatContext {
  const ProjectedVoxel* projected;
  const std::uint32_t* chunk_counts;
  std::size_t chunks, chunk;
  const FootprintTable* footprint;
  // The bounds of each chunk's runs of kRunLength records (ProjectionOutput::runs), or null
  // (the layer behind the cut, whose records select_behind_cut chose): a run whose rows all
  // miss the band is skipped whole.
  const ProjectedRun* runs = nullptr;
  const SurfaceSet* set;
  std::uint64_t* keys;
  int x0, y0, bw, bh;
  // The slopes p_k, q_k of the box's face planes (FootprintTable holds their pixel terms)
  // and the face each plane's axis is left through.
  float pp[3], pq[3];
  std::uint8_t back[3];
  // The view's front faces (ViewTransform::visible_faces): a voxel with one of them open is
  // projected.
  std::uint8_t visible;
  float half_depth, pixel_mm, margin_mm;
  // The largest curvature the rim test takes (1/mm): a sphere as wide as the box is deep.
  float max_curvature;
  // The least curvature the rim test takes: below it the sphere departs from the plane by
  // less than kMinSagittaPx over the box's half depth, kappa half_depth^2 / 2.
  float min_curvature;
  glm::mat3 to_view;
  // The layer behind the cut (splat_behind_cut only): the plane's depth at buffer pixel
  // (bx, by) is cut_depth[(by + cut_oy) * cut_stride + bx + cut_ox] (the clip raster, NaN
  // outside the polygon).
  const float* cut_depth = nullptr;
  int cut_stride = 0, cut_ox = 0, cut_oy = 0;
  // ... and the front buffer's keys, laid out like the layer: a pixel whose front key is not
  // cut away takes that key (build_behind_cut), so the splat leaves it alone.
  const std::uint64_t* front_keys = nullptr;
  // The front buffer's trimmed pixels (splat_band<true, false> only): the band's drops that
  // found their pixel empty, for splat_finish's refill.
  std::vector<TrimmedPixel>* trimmed = nullptr;
};

// |n . view direction| below which a voxel's surface plane may trim its footprint.
constexpr float kGrazing = 0.5f;

// The rim test's sphere replaces the plane only where it departs from it by this much of a
// pixel within the box (SplatContext::min_curvature). On 5 mm slices at 3.3 px/mm the
// ellipsoid's silhouette bias is 0.063 mm with it and 0.056 with the sphere wherever the
// curvature is positive (Silhouettes.FollowTheSubVoxelSurface). On 1 mm grids seen at about a
// pixel a voxel few voxels reach it: 0.1 % of the 256^3 head's grazing voxels at 512x512 and
// 1.2 % of the gyrified cortex's at 320x320, so those frames keep nearly all the plane's bits
// and its cost (bsr_core/bench/ab.sh, splatting B/A 1.03 and 1.04; the frog's new view
// 4.59-4.61 ms against 4.50-4.56 in alternating runs of bsr_io_bench, 2026-12-25). At 0.03 px
// the cortex's substance mismatch fell from 0.297 % to 0.273 % (Accuracy), but the frog's new
// view took 4.77-4.84 ms against 4.49-4.54.
constexpr double kMinSagittaPx = 0.1;

// Voxels whose pixel and phase splat_band finds in one loop before their hidden tests. With
// that chain inside the hidden tests' loop, the frog's new view took 5.93-6.03 ms against
// 4.79-5.01 (bsr_io_bench FrogNewView/512/2, alternating runs, 2026-12-24); blocks of 16, 64
// and 128 voxels measured within 2 % of 32.
constexpr std::uint32_t kAhead = 32;

// Bit f set where across[f] shares a face with `mask`, for the six bytes at once: each byte
// masked is below 0x40, so adding 0x7f sets its top bit exactly when it is not zero, and the
// multiply gathers the six top bits into the top byte, byte f to bit f.
inline std::uint8_t faces_toward(const std::array<std::uint8_t, 6>& across, std::uint8_t mask) {
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, across.data(), across.size());
  const std::uint64_t hit = bytes & (std::uint64_t{mask} * 0x010101010101ull);
  const std::uint64_t top = (hit + 0x7f7f7f7f7f7full) & 0x808080808080ull;
  return static_cast<std::uint8_t>(((top >> 7) * 0x0102040810204080ull) >> 56);
}

// Splats every projected voxel's footprint pixels within rows [band_lo, band_hi) of the
// buffer. Per voxel: its integer position, phase and the planes' voxel terms; per pixel, the
// table's precomputed terms (FootprintTable) and one z-buffer update.
// Returns how many voxels it skipped as hidden, of those whose centre row (clamped into the
// buffer) lies in the band, so that the bands' counts add up to each voxel once.
// Behind: the layer behind the cut (splat_behind_cut), over the voxels select_behind_cut()
// kept. Only depths at or behind the plane are stored, and the trim drops nothing.
template <bool Surface, bool Behind>
std::uint64_t splat_band(const SplatContext& ctx, const int band_lo, const int band_hi) {
  std::uint64_t occluded = 0;
  const int phases = ctx.footprint->phases();
  const int padded = ctx.footprint->padded_count();
  const bool may_be_empty = ctx.footprint->has_empty_phase();
  const int x0 = ctx.x0, y0 = ctx.y0, bw = ctx.bw;
  const float pp[3] = {ctx.pp[0], ctx.pp[1], ctx.pp[2]};
  const float pq[3] = {ctx.pq[0], ctx.pq[1], ctx.pq[2]};
  const std::uint8_t back[3] = {ctx.back[0], ctx.back[1], ctx.back[2]};
  const std::uint8_t visible = ctx.visible;
  const float half_depth = ctx.half_depth, r = ctx.pixel_mm, margin_mm = ctx.margin_mm;
  const float max_curvature = ctx.max_curvature, min_curvature = ctx.min_curvature;
  const glm::mat3 to_view = ctx.to_view;
  const FootprintTable& footprint = *ctx.footprint;
  const SurfaceSet& set = *ctx.set;
  std::uint64_t* const keys = ctx.keys;
  const std::size_t chunks = ctx.chunks, chunk = ctx.chunk;
  const ProjectedVoxel* const projected = ctx.projected;
  const std::uint32_t* const chunk_counts = ctx.chunk_counts;
  struct {
    int iu[kAhead], iv[kAhead], phase[kAhead];
    float fu[kAhead], fv[kAhead];
  } ahead;
  static_assert(kRunLength % kAhead == 0, "a block of records lies in one run");
  const ProjectedRun* const runs = ctx.runs;
  const std::size_t runs_per_chunk = chunk / kRunLength;
  // A band of every row needs no run test.
  const bool test_runs = runs != nullptr && (band_lo > 0 || band_hi < ctx.bh);
  for (std::size_t c = 0; c < chunks; ++c) {
    const ProjectedVoxel* src = projected + c * chunk;
    const std::uint32_t count = chunk_counts[c];
    for (std::uint32_t block = 0; block < count; block += kAhead) {
      if (test_runs && block % kRunLength == 0) {
        // The voxel test below, by1 < band_lo || by0 >= band_hi, for every record of the run
        // at once: floor is monotonic, so its rows lie within floor(v0) + dy_min() and
        // floor(v1) + dy_max() (FootprintTable). Without it each band scans all its substance's
        // records: the gyrified cortex split into two bands a substance took 1.07x as long a frame
        // (bsr_core/bench/ab.sh, BSR_AB_SCENE=cortex, two threads; splatting 1.11x, 2026-12-25).
        const ProjectedRun& run = runs[c * runs_per_chunk + block / kRunLength];
        if (floor_to_int(run.v1) + footprint.dy_max() - y0 < band_lo ||
            floor_to_int(run.v0) + footprint.dy_min() - y0 >= band_hi) {
          block += kRunLength - kAhead;
          continue;
        }
      }
      const std::uint32_t nb = std::min(kAhead, count - block);
      // Each voxel's pixel, sub-pixel position and phase, for the block ahead of its hidden
      // tests: a loop with no branch, so that the float-to-int chain of one voxel overlaps the
      // next voxels' instead of standing before each hidden test's unpredictable branch.
      for (std::uint32_t k = 0; k < nb; ++k) {
        const ProjectedVoxel& pv = src[block + k];
        const int iu = floor_to_int(pv.u);
        const int iv = floor_to_int(pv.v);
        const float fu = pv.u - static_cast<float>(iu);
        const float fv = pv.v - static_cast<float>(iv);
        const auto fphases = static_cast<float>(phases);
        ahead.iu[k] = iu;
        ahead.iv[k] = iv;
        ahead.fu[k] = fu;
        ahead.fv[k] = fv;
        ahead.phase[k] = std::min(phases - 1, static_cast<int>(fv * fphases)) * phases +
                         std::min(phases - 1, static_cast<int>(fu * fphases));
      }
      for (std::uint32_t k = 0; k < nb; ++k) {
        const ProjectedVoxel& pv = src[block + k];
        const int iu = ahead.iu[k], iv = ahead.iv[k], phase = ahead.phase[k];
        const float fu = ahead.fu[k], fv = ahead.fv[k];
        if (may_be_empty && footprint.begin(phase) == footprint.end(phase)) continue;
        const FootprintTable::Pixel* first =
            padded > 0 ? footprint.padded(phase) : footprint.begin(phase);
        const FootprintTable::Pixel* last = padded > 0 ? first + padded : footprint.end(phase);
        const FootprintTable::Extent& ext = footprint.extent(phase);
        const int by0 = iv + ext.dy0 - y0, by1 = iv + ext.dy1 - y0;
        if (by1 < band_lo || by0 >= band_hi) continue;
        const int bx0 = iu + ext.dx0 - x0, bx1 = iu + ext.dx1 - x0;
        if constexpr (Behind) {
          if (bx1 < 0 || bx0 >= bw) continue;
        }
        const bool checked = bx0 < 0 || bx1 >= bw || by0 < band_lo || by1 >= band_hi;
        // Most voxels' footprints lie wholly inside the band: they run without per-pixel
        // bounds tests (Checked = false).
        const auto splat_voxel = [&]<bool Checked>() {
          const std::int64_t origin =
              static_cast<std::int64_t>(iv - y0) * bw + static_cast<std::int64_t>(iu - x0);
          const auto inside = [&](const FootprintTable::Pixel* px) {
            if constexpr (!Checked) return true;
            const int x = iu + px->dx - x0, y = iv + px->dy - y0;
            return x >= 0 && x < bw && y >= band_lo && y < band_hi;
          };
          const auto slot_of = [&](const FootprintTable::Pixel* px) -> std::uint64_t& {
            return keys[origin + static_cast<std::int64_t>(px->dy) * bw + px->dx];
          };
          // Exactly hidden: every footprint pixel already holds a depth nearer than the nearest
          // this voxel can write (w + dw with dw >= -half_depth, and float rounding is monotonic),
          // so no store below could change the buffer. Tested before the voxel's set-up and pixel
          // work. Its occluders of the same substance mostly come first in projection's
          // nearest-slice-first walk: 57 % of the projected voxels of the 256^3 phantom at 512x512
          // are skipped here.
          {
            const std::uint32_t nearest = ordered_bits(pv.w - half_depth);
            bool hidden = true;
            for (const FootprintTable::Pixel* px = first; px != last; ++px) {
              if (inside(px) && static_cast<std::uint32_t>(slot_of(px) >> 32) >= nearest) {
                hidden = false;
                break;
              }
            }
            if (hidden) {
              const int centre_row = std::clamp(iv - y0, 0, ctx.bh - 1);
              occluded += static_cast<std::uint64_t>(centre_row >= band_lo && centre_row < band_hi);
              return;
            }
          }
          // The voxel's share of the face planes: p_k fu + q_k fv.
          const float v0 = pp[0] * fu + pq[0] * fv, v1 = pp[1] * fu + pq[1] * fv,
                      v2 = pp[2] * fu + pq[2] * fv;
          // The voxel's surface plane in view space, n . x <= delta (x in mm from the centre),
          // met by the pixel's ray at depth (delta - a) / n_w, a = (n_u du + n_v dv) r_V.
          float nu = 0.0f, nv = 0.0f, inv_nw = 0.0f, delta = 0.0f;
          int plane_kind = 0;  // 0 faces the viewer, 1 faces away, 2 edge-on
          // The faces through which a ray leaving the box has its pixel dropped (below).
          std::uint8_t drop_faces = 0;
          bool may_trim = false;
          // The rim test's sphere, for a convex surface (SurfacePlane::curvature), which
          // curves away from its tangent plane: inside where s(x) + kappa/2 |x - p0|^2 <= 0,
          // s(x) = n . x - delta - margin (x in mm from the voxel's centre, view space; s <= 0
          // alone is the plane's test) and p0 = delta n the plane's foot. Along a pixel's ray
          // x = o + t z, o = (dx r, dy r, 0) the pixel's offset from the centre, that is the
          // quadratic hk t^2 + b t + C <= 0 with hk = kappa/2, b = n_z (1 - kappa delta) and
          // C = a (1 - kappa delta) + hk |o|^2 + hk delta^2 - delta - margin (a = n . o). Its
          // least value over a depth interval is at t_least = -b / kappa clamped into the
          // interval, so the test takes no root. On 5 mm slices, where a grazing ray crosses a
          // box 5 mm deep, the flat plane held a sphere's silhouette 0.099 mm too large and an
          // ellipsoid's 0.153 (Silhouettes.FollowTheSubVoxelSurface, label-only). A voxel
          // whose sphere parts from its plane by less than kMinSagittaPx keeps the plane
          // (curved = false).
          float kappa = 0.0f;
          if constexpr (Surface) {
            const glm::vec3 n = to_view * set.unit_normal[pv.index];
            const SurfacePlane plane = set.plane[pv.index];
            delta = plane.offset_mm;
            nu = n.x * r;
            nv = n.y * r;
            plane_kind = n.z < -1e-6f ? 0 : (n.z > 1e-6f ? 1 : 2);
            // Only surfaces seen at a grazing angle are trimmed: that is where the box staircase
            // misplaces the silhouette, while on a surface facing the viewer a trimmed pixel gains
            // nothing and a wrong plane estimate (a thin layer, a noisy voxel) would open a hole.
            may_trim = std::abs(n.z) < kGrazing;
            inv_nw = plane_kind == 2 ? 0.0f : 1.0f / n.z;
            drop_faces = set.faces[pv.index];
            if (may_trim) {
              // The rim test below drops a pixel whose ray leaves the box through one of
              // these faces. An open face: the ray leaves the substance. A closed face whose
              // neighbour is projected itself (an open face toward the viewer, across): the
              // ray passes through that neighbour's box, so its own footprint covers the pixel
              // and its own plane decides there, as this voxel's does here. Carrying this
              // voxel's plane into that box instead (the test `beyond` below, which still
              // serves a neighbour never projected) kept pixels the surface curves away from:
              // Silhouettes.FollowTheSubVoxelSurface's sphere at 1/1/2.5 was 0.105 mm too
              // large label-only and 0.122 with intensity, and became 0.053 and 0.086 (on the
              // test's volumes of 2026-12-25, sampled 4 x 4 x 4 a voxel before they were
              // sampled finer).
              drop_faces |= faces_toward(set.across[pv.index], visible);
              const float curvature = plane.curvature;
              if (curvature >= min_curvature) kappa = std::min(curvature, max_curvature);
            }
          }
          // Per voxel, one of three per-pixel depths: the plane's (a surface facing the viewer,
          // well conditioned across the footprint), the box's entry (no surface plane, or one
          // facing away that may not trim), or both with the rim test (a grazing surface).
          enum class Mode { Plane, Box, Trim };
          const Mode mode = !Surface          ? Mode::Box
                            : may_trim        ? Mode::Trim
                            : plane_kind == 0 ? Mode::Plane
                                              : Mode::Box;
          const float plane_base = (delta + nu * fu + nv * fv) * inv_nw;
          const std::uint32_t index = pv.index;
          const float w = pv.w;
          // The plane's depths under this footprint, indexed like slot_of (Behind only).
          const std::int64_t cut_origin =
              static_cast<std::int64_t>(iv - y0 + ctx.cut_oy) * ctx.cut_stride +
              static_cast<std::int64_t>(iu - x0 + ctx.cut_ox);
          const auto key_at = [&](const FootprintTable::Pixel* px, float dw) {
            return (static_cast<std::uint64_t>(ordered_bits(w + dw)) << 32) | index | px->pad;
          };
          const auto store = [&](const FootprintTable::Pixel* px, float dw) {
            if constexpr (Behind) {
              // In front of the plane (or outside the polygon, NaN): removed by the cut.
              const float plane =
                  ctx.cut_depth[cut_origin + static_cast<std::int64_t>(px->dy) * ctx.cut_stride +
                                px->dx];
              if (!(w + dw >= plane)) return;
              // Not a pixel the layer finds: the untrimmed splat could beat the front's trimmed
              // key there, and which voxels reach it depends on the need blocks, not the pixel.
              const std::uint64_t fk =
                  ctx.front_keys[origin + static_cast<std::int64_t>(px->dy) * bw + px->dx];
              if (!(from_ordered_bits(static_cast<std::uint32_t>(fk >> 32)) < plane)) return;
            }
            const std::uint64_t key = key_at(px, dw);
            std::uint64_t& slot = slot_of(px);
            slot = std::min(slot, key);  // branch-free: the comparison is unpredictable
          };
          // Depth where the ray enters the voxel box: the union of a substance's boxes then has
          // its exact front surface in the buffer, not a voxel-centre staircase.
          const auto box_entry = [&](const FootprintTable::Pixel* px) {
            const float dw = std::max({px->entry[0] - v0, px->entry[1] - v1, px->entry[2] - v2});
            return std::clamp(dw, -half_depth, half_depth);
          };
          switch (mode) {
            case Mode::Plane:
              for (const FootprintTable::Pixel* px = first; px != last; ++px) {
                if (!inside(px)) continue;
                store(px, std::clamp(plane_base - (nu * px->ox + nv * px->oy) * inv_nw, -half_depth,
                                     half_depth));
              }
              break;
            case Mode::Box:
              for (const FootprintTable::Pixel* px = first; px != last; ++px) {
                if (!inside(px)) continue;
                store(px, box_entry(px));
              }
              break;
            case Mode::Trim: {
              // The phase's own pixels, not the padded list: through the rim test's longer body
              // the padding's extra passes cost more than the fixed count saves. The frog's new
              // view at 512x512, where a voxel covers 1.25-1.47 pixels and the lists are padded
              // to 2-3: 4.62-4.89 ms (median 4.68) against 4.77-4.84 (bsr_io_bench
              // FrogNewView/512/2, five alternating runs, 2026-12-25); splatting B/A 0.99 on the
              // 256^3 head and 0.98 on the cortex (bsr_core/bench/ab.sh), the same bits either
              // way, since a padding pixel's store is a no-op and its drop repeats its
              // original's.
              const FootprintTable::Pixel* const own_first = footprint.begin(phase);
              const FootprintTable::Pixel* const own_last = footprint.end(phase);
              const bool curved = kappa > 0.0f;
              struct {
                float hk = 0.0f, b = 0.0f, k1 = 1.0f, hk_r2 = 0.0f, c0 = 0.0f, t_least = 0.0f;
              } rim;
              if (curved) {
                const float n_z = plane_kind == 2 ? 0.0f : 1.0f / inv_nw;  // n.z, to an ulp
                rim.hk = 0.5f * kappa;
                rim.k1 = 1.0f - kappa * delta;
                rim.b = n_z * rim.k1;
                rim.hk_r2 = rim.hk * r * r;
                rim.c0 = rim.hk * delta * delta - delta - margin_mm;
                rim.t_least = -rim.b / kappa;
              }
              for (const FootprintTable::Pixel* px = own_first; px != own_last; ++px) {
                if (!inside(px)) continue;
                const float dw = box_entry(px);
                const float ex0 = px->exit[0] - v0, ex1 = px->exit[1] - v1, ex2 = px->exit[2] - v2;
                const float exit = std::clamp(std::min({ex0, ex1, ex2}), dw, half_depth);
                const float dxo = px->ox - fu, dyo = px->oy - fv;
                const float a = nu * dxo + nv * dyo;
                bool outside;  // the ray misses the surface's inside within this box
                bool beyond;   // ... and within the next box's depth too
                float cq = 0.0f;
                if (curved) {
                  // The quadric's least value over the box's depth interval (set-up above)
                  // is above zero; beyond is found below, where it is needed.
                  cq = a * rim.k1 + rim.hk_r2 * (dxo * dxo + dyo * dyo) + rim.c0;
                  const float t_in = std::clamp(rim.t_least, dw, exit);
                  outside = (rim.hk * t_in + rim.b) * t_in + cq > 0.0f;
                  beyond = true;
                } else if (plane_kind == 0) {
                  const float meets = (delta + margin_mm - a) * inv_nw;
                  outside = meets > exit;
                  beyond = meets > exit + 2.0f * half_depth;
                } else if (plane_kind == 1) {
                  outside = (delta + margin_mm - a) * inv_nw < dw;
                  beyond = outside;
                } else {
                  outside = a > delta + margin_mm;
                  beyond = outside;
                }
                const float enter = plane_kind == 0 ? (delta - a) * inv_nw : dw;
                // The layer behind the cut keeps every pixel: it is re-splatted block by block
                // as the plane moves, so no refill could tell a hole the trim opened from
                // silhouette there, and the trim's holes showed the background through the
                // far wall of a hollow substance (BehindTheCut.HollowShellShowsItsFarWall,
                // cut_behind_test.cpp: 0.20-0.27 % of the cut's pixels black at 1/1/5 and
                // 0.57-0.78 % at 1/1/8 with the trim, none without it). An outside pixel takes
                // the box's exit depth there, where the ray leaves the voxel.
                if (!Behind && outside) {
                  // Dropped where the ray then leaves the substance (an open face), or enters a
                  // neighbour projected itself (drop_faces, above). Behind another closed face
                  // the same substance continues in a voxel never projected (an interior one, or
                  // one whose open faces all face away): dropped there only where the voxel's
                  // own surface plane (or sphere), carried one box deeper (the box's whole
                  // depth extent), still keeps the ray outside. Keeping every such pixel left a
                  // sphere's silhouette 0.31 voxel too large at 1/1/1 and 0.95 at 1/1/5; with the
                  // plane carried into every closed neighbour, box_offset (box_offset.cpp) and the
                  // 0.1 px margin 0.075 and 0.19 with intensity, and with drop_faces 0.055 and
                  // 0.136 (Silhouettes.FollowTheSubVoxelSurface, on its 4 x 4 x 4-sampled
                  // volumes). What a misplaced plane drops
                  // inside the silhouette, refill_enclosed_trims puts back.
                  const std::uint8_t leaving = ex0 <= ex1 ? (ex0 <= ex2 ? back[0] : back[2])
                                                          : (ex1 <= ex2 ? back[1] : back[2]);
                  if (curved) {
                    const float t_far = std::clamp(rim.t_least, dw, exit + 2.0f * half_depth);
                    beyond = (rim.hk * t_far + rim.b) * t_far + cq > 0.0f;
                  }
                  if ((drop_faces & leaving) != 0 || beyond) {
                    // A drop onto a pixel still empty is kept for the refill: only a pixel that
                    // stays empty can open a hole, and one that holds a key now always will.
                    const std::uint64_t& slot = slot_of(px);
                    if (slot == kEmptyKey) {
                      ctx.trimmed->push_back({static_cast<std::uint32_t>(&slot - keys),
                                              key_at(px, std::clamp(enter, dw, exit))});
                    }
                    continue;
                  }
                }
                store(px, std::clamp(enter, dw, exit));
              }
              break;
            }
          }
        };
        if (checked) {
          splat_voxel.template operator()<true>();
        } else {
          splat_voxel.template operator()<false>();
        }
      }
    }
  }
  return occluded;
}

// What every band of one substance's splat shares: its records, the footprint and the
// view's face planes, and the buffer it writes.
SplatContext make_context(const SurfaceSet& set, const SplatOptions& options,
                          const std::vector<ProjectedVoxel>& projected,
                          const std::vector<std::uint32_t>& chunk_counts, std::size_t chunk,
                          const ViewTransform& vt, const FootprintTable& footprint,
                          SubstanceBuffer& buffer) {
  assert(set.across.size() == set.size() && set.unit_normal.size() == set.size() &&
         set.plane.size() == set.size());
  SplatContext ctx;
  ctx.projected = projected.data();
  ctx.chunk_counts = chunk_counts.data();
  ctx.chunks = chunk_counts.size();
  ctx.chunk = chunk;
  ctx.footprint = &footprint;
  ctx.set = &set;
  ctx.keys = buffer.key.data();
  ctx.x0 = buffer.x0;
  ctx.y0 = buffer.y0;
  ctx.bw = buffer.w;
  ctx.bh = buffer.h;
  for (int k = 0; k < 3; ++k) {
    if (k < vt.front_plane_count) {
      ctx.pp[k] = static_cast<float>(vt.front_planes[static_cast<std::size_t>(k)].y);
      ctx.pq[k] = static_cast<float>(vt.front_planes[static_cast<std::size_t>(k)].z);
      ctx.back[k] = vt.back_face[static_cast<std::size_t>(k)];
    } else {
      // Edge-on faces: the table's terms never win for them, and these add nothing.
      ctx.pp[k] = ctx.pq[k] = 0.0f;
      ctx.back[k] = 0;
    }
  }
  ctx.half_depth = static_cast<float>(vt.half_depth_extent_mm);
  ctx.visible = vt.visible_faces;
  ctx.pixel_mm = static_cast<float>(vt.pixel_mm);
  ctx.margin_mm = static_cast<float>(options.margin_px * vt.pixel_mm);
  ctx.max_curvature = static_cast<float>(0.5 / vt.half_depth_extent_mm);
  ctx.min_curvature = static_cast<float>(2.0 * kMinSagittaPx * vt.pixel_mm /
                                         (vt.half_depth_extent_mm * vt.half_depth_extent_mm));
  ctx.to_view = glm::mat3(vt.rotation);
  return ctx;
}

}  // namespace

int splat_begin(const ProjectionResult& extent, const ViewTransform& vt,
                const FootprintTable& footprint, SubstanceBuffer& buffer, int bands) {
  assert(bands > 0);
  buffer.tiles.clear();
  if (buffer.trim.bands.size() < static_cast<std::size_t>(bands)) {
    buffer.trim.bands.resize(static_cast<std::size_t>(bands));
  }
  for (auto& band : buffer.trim.bands) band.clear();
  if (extent.u_max < extent.u_min) {
    buffer.x0 = buffer.y0 = buffer.w = buffer.h = 0;
    buffer.key.clear();
    buffer.shade.clear();
    return 0;
  }
  const int x0 =
      std::max(0, static_cast<int>(std::floor(extent.u_min - footprint.half_width())) - 1);
  const int y0 =
      std::max(0, static_cast<int>(std::floor(extent.v_min - footprint.half_height())) - 1);
  const int x1 =
      std::min(vt.width, static_cast<int>(std::ceil(extent.u_max + footprint.half_width())) + 2);
  const int y1 =
      std::min(vt.height, static_cast<int>(std::ceil(extent.v_max + footprint.half_height())) + 2);
  buffer.x0 = x0;
  buffer.y0 = y0;
  buffer.w = std::max(0, x1 - x0);
  buffer.h = std::max(0, y1 - y0);
  const std::size_t area = static_cast<std::size_t>(buffer.w) * buffer.h;
  assign_buffer(buffer.key, area, kEmptyKey);
  resize_buffer(buffer.shade, area);
  // Zero between frames (refill_enclosed_trims clears what it marks): only the growth is set.
  if (buffer.trim.mark.size() < area) buffer.trim.mark.resize(area, 0);
  return area == 0 ? 0 : buffer.h;
}

// A band of rows owns its pixels: every voxel's footprint rows inside it are splatted by the
// band alone, so the z-buffer needs no atomics, and the minimum key (depth, then voxel index)
// wins whatever the order, so the result does not depend on how the rows are split.
std::uint64_t splat_rows(const SurfaceSet& set, const SplatOptions& options,
                         const ProjectionOutput& projection, const ViewTransform& vt,
                         const FootprintTable& footprint, SubstanceBuffer& buffer, int lo, int hi,
                         int band) {
  assert(projection.chunk > 0);
  assert(0 <= lo && lo <= hi && hi <= buffer.h);
  assert(band >= 0 && static_cast<std::size_t>(band) < buffer.trim.bands.size());
  SplatContext ctx = make_context(set, options, projection.projected, projection.chunk_counts,
                                  projection.chunk, vt, footprint, buffer);
  ctx.trimmed = &buffer.trim.bands[static_cast<std::size_t>(band)];
  ctx.runs = projection.runs.data();
  return options.surface ? splat_band<true, false>(ctx, lo, hi)
                         : splat_band<false, false>(ctx, lo, hi);
}

void splat_finish(const ViewTransform& vt, SubstanceBuffer& buffer) {
  buffer.tiles.clear();
  if (buffer.w <= 0 || buffer.h <= 0) return;
  refill_enclosed_trims(vt, buffer);
  const std::uint64_t* keys = buffer.key.data();
  const int x0 = buffer.x0, y0 = buffer.y0, bw = buffer.w, bh = buffer.h;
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

void splat_behind_cut(const SurfaceSet& set, const SplatOptions& options,
                      const std::vector<ProjectedVoxel>& projected,
                      const std::vector<std::uint32_t>& chunk_counts,
                      const std::vector<ProjectedRun>& runs, std::size_t chunk,
                      const ViewTransform& vt, const FootprintTable& footprint,
                      const ClipRaster& clip, const PlaneDepth& before, const CutNeed& need,
                      const SubstanceBuffer& front, BehindLayer& layer, BehindCutScratch& scratch,
                      int threads) {
  assert(chunk > 0 && clip.active);
  SubstanceBuffer& behind = layer.buffer;
  assert(front.x0 == behind.x0 && front.y0 == behind.y0 && front.w == behind.w &&
         front.h == behind.h);
  assert(behind.key.size() == static_cast<std::size_t>(behind.w) * behind.h);
  assert(layer.plane.size() == behind.key.size());
  // need's rectangle lies inside the layer's (build_behind_cut finds it there).
  assert(need.x0 >= behind.x0 && need.y0 >= behind.y0 && need.x1 <= behind.x0 + behind.w &&
         need.y1 <= behind.y0 + behind.h);
  if (!need.any()) return;
  select_behind_cut(projected, chunk_counts, runs, chunk, vt, footprint, clip, before, need,
                    scratch, threads);
  SplatContext ctx = make_context(set, options, scratch.selected, scratch.selected_counts, chunk,
                                  vt, footprint, behind);
  // The plane's depth per layer pixel, NaN outside the polygon: this frame's, laid out like the
  // layer.
  ctx.cut_depth = layer.plane.data();
  ctx.cut_stride = behind.w;
  ctx.cut_ox = 0;
  ctx.cut_oy = 0;
  ctx.front_keys = front.key.data();
  // Rows outside need's hold no pixel to find: the bands cover need's rows only.
  const int row0 = need.y0 - behind.y0, rows = need.y1 - need.y0;
  const int bands = std::max(1, std::min(threads, rows));
#pragma omp parallel for num_threads(threads) schedule(static, 1)
  for (int band = 0; band < bands; ++band) {
    const int lo = row0 + rows * band / bands, hi = row0 + rows * (band + 1) / bands;
    if (options.surface) {
      splat_band<true, true>(ctx, lo, hi);
    } else {
      splat_band<false, true>(ctx, lo, hi);
    }
  }
}

}  // namespace bsr::detail
