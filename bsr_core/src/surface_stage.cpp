// Stage 1: the surface voxels' normals and sub-voxel offsets (the voxels and their six-face
// masks: surface_voxels.cpp; the offset's inversion of the box distribution: box_offset.cpp).
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <omp.h>

#include "bsr/gradient.hpp"
#include "internal/box_offset.hpp"
#include "internal/gradient_kernel.hpp"
#include "internal/interior_means.hpp"
#include "internal/normal_decode.hpp"
#include "internal/sheet_normal.hpp"
#include "internal/stages.hpp"

namespace bsr::detail {

namespace {

// The trilinear cell of a continuous index position, clamped to the grid: its corners'
// indices per axis and the position's fractions within it.
struct TrilinearCell {
  std::int64_t x[2], y[2], z[2];
  double fx, fy, fz;
};
TrilinearCell trilinear_cell(const Volume& v, const glm::dvec3& p) {
  const std::int64_t nx = v.dims[0], ny = v.dims[1], nz = v.dims[2];
  const glm::dvec3 q =
      glm::clamp(p, glm::dvec3(0.0),
                 glm::dvec3(static_cast<double>(nx - 1), static_cast<double>(ny - 1),
                            static_cast<double>(nz - 1)));
  const auto i0 = static_cast<std::int64_t>(std::floor(q.x));
  const auto j0 = static_cast<std::int64_t>(std::floor(q.y));
  const auto k0 = static_cast<std::int64_t>(std::floor(q.z));
  return {{i0, std::min(i0 + 1, nx - 1)}, {j0, std::min(j0 + 1, ny - 1)},
          {k0, std::min(k0 + 1, nz - 1)}, q.x - static_cast<double>(i0),
          q.y - static_cast<double>(j0),  q.z - static_cast<double>(k0)};
}

// Trilinear intensity at a continuous index position, clamped to the grid.
double sample_trilinear(const Volume& v, const glm::dvec3& p) {
  const std::int64_t nx = v.dims[0], ny = v.dims[1];
  const TrilinearCell c = trilinear_cell(v, p);
  const double fx = c.fx, fy = c.fy, fz = c.fz;
  auto at = [&](int a, int b, int d) {
    return static_cast<double>(
        v.intensity[static_cast<std::size_t>(c.x[a] + nx * (c.y[b] + ny * c.z[d]))]);
  };
  const double c00 = at(0, 0, 0) * (1 - fx) + at(1, 0, 0) * fx;
  const double c10 = at(0, 1, 0) * (1 - fx) + at(1, 1, 0) * fx;
  const double c01 = at(0, 0, 1) * (1 - fx) + at(1, 0, 1) * fx;
  const double c11 = at(0, 1, 1) * (1 - fx) + at(1, 1, 1) * fx;
  return (c00 * (1 - fy) + c10 * fy) * (1 - fz) + (c01 * (1 - fy) + c11 * fy) * fz;
}

}  // namespace

namespace {

// Grids whose coarsest spacing is more than this many times the finest refine the
// intensity gradient by the ramp fit (gradient_kernel.hpp, RampFit). Below it the stencil
// alone meets the stress suite's bounds (at z/x 2.5 ZH 3x3x3 has 1.9 degrees mean error on
// exact planes), and the fit's cost would buy little: 75 samples and up to eight 4x4 solves
// a voxel, 0.64-0.76 s against 84 ms for ZH alone on a 512x512x40 head on two threads
// (BM_SurfaceDetermination/3). At z/x 5 the stencil alone misses them.
constexpr double kThickSliceRatio = 3.0;

// One request's kernels, bound to the grid: the intensity operator of its surface
// character, the next wider one for the label mask, the central difference that orients (and
// ZH 3x3x3 of the mask where it vanishes), and on thick slices the ramp fit that refines the
// intensity gradient.
struct BoundKernels {
  GradientKernel intensity, label, mask, diagonal;
  std::vector<std::int64_t> intensity_linear, label_linear, mask_linear, diagonal_linear;
  bool thick_slices = false;
  RampFit ramp;
  // Label-only sub-voxel offset: the mask's block half-size per axis (normal_of_voxel).
  int mask_block[3] = {1, 1, 1};
  // A one-voxel layer's sheet normal: its axes and ball (sheet_normal.hpp).
  LayerBall layer;
};

BoundKernels bind_kernels(const Volume& volume, SurfaceCharacter character) {
  BoundKernels k;
  const glm::dvec3& h = volume.spacing;
  k.thick_slices = volume.has_intensity() &&
                   std::max({h.x, h.y, h.z}) > kThickSliceRatio * std::min({h.x, h.y, h.z});
  if (k.thick_slices) k.ramp = RampFit::for_spacing(h, volume.dims);
  k.intensity = GradientKernel::for_character(character, volume.spacing);
  // Label-only volumes (and flat intensities) take the gradient of the substance's own mask
  // by a Gaussian operator (GradientKernel::for_mask): a binary mask's staircase needs a
  // wide, rotation-invariant support (measured on the label-only phantom in gradient.cpp).
  k.label = GradientKernel::for_mask(character, volume.spacing);
  k.mask = GradientKernel::central_difference(volume.spacing);
  // A surface voxel whose outside neighbours are all diagonal has no central difference:
  // ZH 3x3x3 of the mask, which sees all 26, orients its normal (without it the normal kept
  // the intensity gradient's sign, inward where the substance is the brighter side:
  // Normals.ThickSlicesFollowABoxSampledPlane).
  k.diagonal = GradientKernel::zucker_hummel(1, volume.spacing);
  k.diagonal_linear = k.diagonal.linear_offsets(volume.dims);
  k.intensity_linear = k.intensity.linear_offsets(volume.dims);
  k.label_linear = k.label.linear_offsets(volume.dims);
  k.mask_linear = k.mask.linear_offsets(volume.dims);
  // About one coarsest spacing each side on every axis, and at least two finest, at most 3
  // voxels (normal_of_voxel).
  const double coarsest = std::max({h.x, h.y, h.z});
  const double block_reach = std::max(coarsest, 2.0 * std::min({h.x, h.y, h.z}));
  for (int a = 0; a < 3; ++a) {
    k.mask_block[a] = std::clamp(static_cast<int>(std::lround(block_reach / h[a])), 1, 3);
  }
  k.layer = LayerBall::for_grid(volume);
  return k;
}

// The intensity 1.5 widths either side of index position c along the unit grid direction n
// (width: the voxel box's extent along n, so both lie past a planar boundary's ramp).
std::pair<double, double> across_boundary(const Volume& volume, const glm::dvec3& c,
                                          const glm::dvec3& n) {
  const double width = std::abs(n.x) * volume.spacing.x + std::abs(n.y) * volume.spacing.y +
                       std::abs(n.z) * volume.spacing.z;
  const glm::dvec3 step = 1.5 * width * n / volume.spacing;  // index units
  return {sample_trilinear(volume, c - step), sample_trilinear(volume, c + step)};
}

// The label across most of the voxel's open faces (the smaller label on a tie, so the
// background wins where it is one of them): the material the voxel's boundary faces.
std::uint16_t outside_label(const Volume& volume, std::uint16_t label, std::int64_t i,
                            std::int64_t j, std::int64_t k) {
  std::uint16_t seen[6];
  int votes[6] = {0, 0, 0, 0, 0, 0};
  int kinds = 0;
  const std::int64_t at[3] = {i, j, k};
  for (int axis = 0; axis < 3; ++axis) {
    for (const int step : {-1, 1}) {
      std::int64_t p[3] = {at[0], at[1], at[2]};
      p[axis] += step;
      if (p[axis] < 0 || p[axis] >= volume.dims[axis]) continue;
      const std::uint16_t l = volume.labels[static_cast<std::size_t>(
          p[0] + volume.dims[0] * (p[1] + volume.dims[1] * p[2]))];
      if (l == label) continue;
      int w = 0;
      while (w < kinds && seen[w] != l) ++w;
      if (w == kinds) seen[kinds++] = l;
      ++votes[w];
    }
  }
  if (kinds == 0) return label;  // only diagonal neighbours differ
  int best = 0;
  for (int w = 1; w < kinds; ++w) {
    if (votes[w] > votes[best] || (votes[w] == votes[best] && seen[w] < seen[best])) best = w;
  }
  return seen[best];
}

// Whether two intensities differ by more than rounding: the contrast a ramp fit (fitted_normal)
// or a sub-voxel offset (normal_of_voxel) divides by. False where either is NaN.
inline bool distinct_intensities(double a, double b) {
  return std::abs(a - b) > 1e-6 * (std::abs(a) + std::abs(b) + 1.0);
}

// The mask "not `label`" over the grid's labels, for the gradient operators: the outside
// material's complement, whose boundary is the one a voxel facing that material shows.
inline auto not_label(const std::uint16_t* labels, std::uint16_t label) {
  return [labels, label](std::int64_t idx) { return labels[idx] != label ? 1.0 : 0.0; };
}

// The ramp fit's shading normal at surface voxel (i, j, k) of `label` (thick slices with
// intensity), or `fallback` where the fit has no contrast or no solution. g: the stencil's
// gradient; toward: the direction into the substance; i_in, i_out: the intensities either
// side of it along the stencil's normal.
//
// The fit models two materials, the substance and what lies outside it. Where a layer is
// thinner than the fit's reach, a third material's samples break that model: on the head
// phantom at 1/1/5 the skin, 3 mm thick over the skull at the crown, is a single slice with
// air above and skull below, the skull's samples read as the ramp going back down, and the
// crown's normals came out in the slice plane (`bsr-bench stress`'s anisotropy case at z/x 5:
// 3.20 / 12.4 degrees mean / 95th before this, 2.05 / 5.93 after).
// There the fit counts samples of the substance and of its outside material (outside_label)
// by value, and a third material's as a plateau on its own side of the boundary: the
// substance's where it lies inside (along the gradient of "not the outside material"), the
// outside's where it lies beyond. The plateaus are then the two materials' interior means,
// not samples along the stencil's normal, which the third material reaches too.
//
// A wall thinner than the fit's reach with the same material on both sides (a hollow shell, a
// cyst, a 4 mm wall in 5 mm slices, where the fit reaches 4 mm in plane) breaks it the same
// way: the wall's far side reads as the ramp going back down, and the fitted normal turns
// toward the wall's own plane. There the outside material's samples that lie across the wall,
// more than 1.5 widths inside along the stencil's normal (past the near side's ramp, as
// across_boundary's samples are), count as the substance's plateau, and the plateaus are the
// two materials' interior means (the samples along the normal reach the far side too).
// Silhouettes.FollowTheSubVoxelSurface, the thin shell (40/36 mm) at 1/1/5 with intensity,
// 2026-12-25: 0.553 -> 0.334 mm (the 7 mm wall 0.017 -> 0.012, the sphere and the ellipsoid
// unchanged); with the sheet's normal of a one-voxel layer as well (layer_normal), 0.048, and
// 0.164 with that alone.
glm::dvec3 fitted_normal(const Volume& volume, const BoundKernels& kern, std::uint16_t label,
                         std::int64_t i, std::int64_t j, std::int64_t k,
                         const std::vector<double>& plateaus, const glm::dvec3& g,
                         const glm::dvec3& toward, double i_in, double i_out,
                         const glm::dvec3& fallback, double* scratch) {
  const float* data = volume.intensity.data();
  const std::uint16_t* labels = volume.labels.data();
  const std::int64_t* dims = volume.dims;
  const std::uint16_t outside = outside_label(volume, label, i, j, k);
  bool third = false;
  bool hollow = false;
  // Into the substance along the stencil's gradient, and the distance along it past which a
  // sample of the outside material lies across the wall.
  const double g_len = glm::length(g);
  const glm::dvec3 in_dir =
      g_len > 0.0 ? (glm::dot(g, toward) > 0.0 ? g : -g) / g_len : glm::dvec3(0.0);
  const double across = 1.5 * glm::dot(glm::abs(in_dir), volume.spacing);
  const std::vector<RampFit::Tap>& taps = kern.ramp.taps;
  const auto across_wall = [&](std::size_t t) { return glm::dot(taps[t].q, in_dir) > across; };
  if (outside != label && !plateaus.empty()) {
    const RampFit& f = kern.ramp;
    const bool interior = i >= f.radius[0] && j >= f.radius[1] && k >= f.radius[2] &&
                          i + f.radius[0] < dims[0] && j + f.radius[1] < dims[1] &&
                          k + f.radius[2] < dims[2];
    const std::int64_t base = i + dims[0] * (j + dims[1] * k);
    for (std::size_t t = 0; t < f.taps.size() && !third; ++t) {
      std::int64_t at = base + f.linear[t];
      if (!interior) {
        const auto& o = f.taps[t].offset;
        const std::int64_t x = std::clamp<std::int64_t>(i + o[0], 0, dims[0] - 1);
        const std::int64_t y = std::clamp<std::int64_t>(j + o[1], 0, dims[1] - 1);
        const std::int64_t z = std::clamp<std::int64_t>(k + o[2], 0, dims[2] - 1);
        at = x + dims[0] * (y + dims[1] * z);
      }
      third = labels[at] != label && labels[at] != outside;
      hollow = hollow || (labels[at] == outside && across_wall(t));
    }
  }
  glm::dvec3 fitted;
  glm::dvec3 into = toward;
  const bool hollow_fit = hollow && !third && std::isfinite(plateaus[label]) &&
                          std::isfinite(plateaus[outside]) &&
                          distinct_intensities(plateaus[label], plateaus[outside]);
  if (hollow_fit) {
    const double p_in = plateaus[label];
    const auto sample = [&](std::int64_t idx, std::size_t t) {
      return labels[idx] == outside && across_wall(t) ? p_in : static_cast<double>(data[idx]);
    };
    fitted = kern.ramp.apply(dims, i, j, k, sample, std::min(p_in, plateaus[outside]),
                             std::max(p_in, plateaus[outside]), g, scratch);
  } else if (!third) {
    if (!distinct_intensities(i_in, i_out)) return fallback;
    const double lo = std::min(i_in, i_out), hi = std::max(i_in, i_out);
    fitted = kern.ramp.apply(
        dims, i, j, k,
        [data](std::int64_t idx, std::size_t) { return static_cast<double>(data[idx]); }, lo, hi, g,
        scratch);
  } else {
    const double p_in = plateaus[label], p_out = plateaus[outside];
    if (!(std::isfinite(p_in) && std::isfinite(p_out))) return fallback;
    if (!distinct_intensities(p_in, p_out)) return fallback;
    const double lo = std::min(p_in, p_out), hi = std::max(p_in, p_out);
    // Into the substance: up the gradient of "not the outside material", by central
    // difference, or by ZH 3x3x3 where that vanishes.
    const auto not_outside = not_label(labels, outside);
    into = kern.mask.apply(dims, i, j, k, not_outside, kern.mask_linear.data());
    if (!(glm::length(into) > 0.0)) {
      into = kern.diagonal.apply(dims, i, j, k, not_outside, kern.diagonal_linear.data());
    }
    if (!(glm::length(into) > 0.0)) return fallback;
    const auto sample = [&](std::int64_t idx, std::size_t t) {
      const std::uint16_t l = labels[idx];
      if (l == label || l == outside) return static_cast<double>(data[idx]);
      return glm::dot(taps[t].q, into) >= 0.0 ? p_in : p_out;
    };
    // Start from the boundary the masks give: a ramp across one voxel's width along it.
    const glm::dvec3 u = glm::normalize(into);
    const double width = glm::dot(glm::abs(u), volume.spacing);
    fitted = kern.ramp.apply(dims, i, j, k, sample, lo, hi, u * ((p_in - p_out) / width), scratch);
  }
  const double flen = glm::length(fitted);
  if (!(flen > 1e-9)) return fallback;
  return (glm::dot(fitted, into) > 0.0 ? -fitted : fitted) / flen;
}

// The substance's intensity for the sub-voxel offset, given across_boundary's samples. On a
// wall thinner than 1.5 widths with the same material on both sides (a hollow shell: a 4 mm
// wall on 2.5 or 5 mm slices, a cyst, a skull between two layers of one tissue), the inside
// sample lies past the wall or on its far ramp, where the outside material comes back, and
// its contrast with the outside falls short: f comes out too large and the surface is placed
// outward (on the shell at 1/1/5, planes 1.2-1.7 mm outside the sphere where they belong
// within 0.1). That is told by the labels of the sample's trilinear cell: substance and
// outside material only, and not all substance. There the substance's interior mean
// (interior_means) is its intensity; a substance with no interior voxel keeps the samples
// 0.5-1.25 widths inside that still lie in the substance, the one of largest contrast with
// the outside. A cell that meets a third material keeps the sample (the phantom's 3 mm skin
// over its skull: taking the interior mean there too moved the phantom's depth RMSE at
// 1/1/2.5 from 0.567 to 0.629 voxel, accuracy_test.cpp). A substance whose intensity varies
// over the image (an MR bias field, or one label over tissues of different intensity, as a
// "brain" over grey and white matter) takes its mean there, not its local value: on a wall
// this thin the local samples hold no plateau at all. Silhouettes.FollowTheSubVoxelSurface, the
// shell with intensity, 2026-12-24: 0.397 -> 0.132 mm at 1/1/2.5 and 0.917 -> 0.671 at 1/1/5
// (0.577 and 1.105 with the sample alone); the phantom's Accuracy at 1/1/2.5: substance
// mismatch 1.068 -> 1.074 %, depth RMSE 0.567 voxel unchanged.
double inside_intensity(const Volume& volume, std::uint16_t label, std::int64_t i, std::int64_t j,
                        std::int64_t k, const glm::dvec3& n, double width, double i_in,
                        double i_out, const std::vector<double>& plateaus) {
  const std::int64_t nx = volume.dims[0], ny = volume.dims[1], nz = volume.dims[2];
  const auto label_of = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    return volume.labels[static_cast<std::size_t>(x + nx * (y + ny * z))];
  };
  const glm::dvec3 c(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
  const glm::dvec3 step = width * n / volume.spacing;  // one width, in index units
  // across_boundary's inside sample's cell.
  const TrilinearCell cell = trilinear_cell(volume, c - 1.5 * step);
  const auto corner_label = [&](int corner) {
    return label_of(cell.x[corner & 1], cell.y[(corner >> 1) & 1], cell.z[corner >> 2]);
  };
  bool inside = true;
  for (int corner = 0; corner < 8 && inside; ++corner) {
    inside = corner_label(corner) == label;
  }
  if (inside) return i_in;
  const std::uint16_t outside = outside_label(volume, label, i, j, k);
  if (outside == label) return i_in;
  for (int corner = 0; corner < 8; ++corner) {
    const std::uint16_t l = corner_label(corner);
    if (l != label && l != outside) return i_in;  // a third material
  }
  if (!plateaus.empty() && std::isfinite(plateaus[label])) return plateaus[label];
  double best = i_in;
  for (const double d : {0.5, 0.75, 1.0, 1.25}) {
    const glm::dvec3 p = c - d * step;
    if (label_of(std::clamp<std::int64_t>(std::llround(p.x), 0, nx - 1),
                 std::clamp<std::int64_t>(std::llround(p.y), 0, ny - 1),
                 std::clamp<std::int64_t>(std::llround(p.z), 0, nz - 1)) != label) {
      continue;
    }
    const double sample = sample_trilinear(volume, p);
    if (std::abs(sample - i_out) > std::abs(best - i_out)) best = sample;
  }
  return best;
}

// The encoded normal and sub-voxel offset of the surface voxel (i, j, k) of the substance
// with `label`. scratch: 4 kern.ramp.taps.size() values. `plateaus`: interior_means() where the
// volume has intensity, else empty.
void normal_of_voxel(const Volume& volume, const BoundKernels& kern, const glm::dmat3& to_world,
                     NormalEncoding encoding, std::uint16_t label, std::int64_t i, std::int64_t j,
                     std::int64_t k, const std::vector<double>& plateaus, double* scratch,
                     std::uint16_t& normal_out, float& offset_out) {
  const bool has_intensity = volume.has_intensity();
  const float* data = has_intensity ? volume.intensity.data() : nullptr;
  const std::uint16_t* labels = volume.labels.data();
  const auto inside = [labels, label](std::int64_t idx) {
    return labels[idx] == label ? 1.0 : 0.0;
  };
  glm::dvec3 g(0.0);
  if (has_intensity) {
    g = kern.intensity.apply(
        volume.dims, i, j, k, [data](std::int64_t idx) { return static_cast<double>(data[idx]); },
        kern.intensity_linear.data());
  }
  // Where the intensity is flat (a constant image, or two substances of equal intensity)
  // the label mask still has a boundary: fall back to it rather than encode a zero vector.
  const bool from_intensity = glm::length(g) > 1e-9;
  // The gradient of "not the material the voxel faces": it points away from that material,
  // into the substance, by construction.
  bool from_faced_mask = false;
  if (!from_intensity) {
    // The mask operator differentiates "not the material the voxel faces" rather than the
    // substance's own mask: the two are the same where the substance meets one material, and
    // where a layer is thinner than the operator's reach (the phantom's 3 mm skin at the
    // crown, one 5 mm slice with air above and skull below) the substance's own mask falls off
    // on both sides and its gradient lies in the slice plane, while the boundary with what
    // the voxel faces stays whole.
    const std::uint16_t outside = outside_label(volume, label, i, j, k);
    const auto not_outside = not_label(labels, outside);
    from_faced_mask = outside != label;
    g = outside != label
            ? kern.label.apply(volume.dims, i, j, k, not_outside, kern.label_linear.data())
            : kern.label.apply(volume.dims, i, j, k, inside, kern.label_linear.data());
  }
  // Orient the normal out of the substance: the gradient of its own mask points in. Where its
  // central difference vanishes, the faced material's mask gradient orients itself when the
  // normal is that gradient, and the diagonal neighbours' ZH 3x3x3 orients the rest. On a layer
  // one slice thick the substance's own mask falls off on both sides, and the diagonal
  // operator's sign there is the balance of the two sides, not the outside
  // (Normals.AOneSliceLabelLayerPointsTowardWhatItFaces: 0 of 64 normals pointed to the air).
  const glm::dvec3 mask_grad =
      kern.mask.apply(volume.dims, i, j, k, inside, kern.mask_linear.data());
  const bool oriented = glm::length(mask_grad) > 0.0;
  const glm::dvec3 toward = oriented          ? mask_grad
                            : from_faced_mask ? g
                                              : kern.diagonal.apply(volume.dims, i, j, k, inside,
                                                                    kern.diagonal_linear.data());
  const double flip = glm::dot(g, toward) > 0.0 ? -1.0 : 1.0;
  const double glen = glm::length(g);
  const glm::dvec3 n_grid = glen > 0.0 ? flip * g / glen : glm::dvec3(0, 0, 1);
  // The intensities 1.5 widths inside and outside along it: the sub-voxel position's ends
  // below, and the ramp fit's plateaus.
  const glm::dvec3 c(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
  const bool fit = kern.thick_slices && from_intensity;
  const auto [i_in, i_out] = has_intensity && (oriented || fit)
                                 ? across_boundary(volume, c, n_grid)
                                 : std::pair<double, double>(0.0, 0.0);
  // The shading normal: on thick slices the ramp fit's (from the stencil's gradient as it
  // came, before orienting), the stencil's elsewhere. The sub-voxel position stays with the
  // stencil's direction: on a layer thinner than the fit's reach (a 4 mm shell in 5 mm slices)
  // the fit sees both its faces, and positions along its direction put the shell's far wall,
  // seen through a cut, at the wall's depth on 99.48 % of the pixels (BehindTheCut, 1/1/5
  // with intensity, measured with a denser fit), against 99.79 % with the stencil alone and
  // 99.70 % with this split (mean depth error 0.90, 0.81 mm).
  glm::dvec3 n_shade = n_grid;
  if (fit) {
    n_shade = fitted_normal(volume, kern, label, i, j, k, plateaus, g, toward, i_in, i_out, n_grid,
                            scratch);
  }
  // Sub-voxel surface position from the partial-volume fraction f of the voxel: a box
  // straddling a planar boundary is f inside, so the boundary sits where the box's own
  // distribution along the normal leaves f inside (box_offset; (f - 1/2) w, w the box's width
  // along the normal, only for an axis-aligned normal). f comes from the voxel's intensity between
  // the intensities one and a half widths inside and outside; label-only volumes use the mask's
  // mean over a block about one coarsest spacing each side (below). Where contrast or orientation
  // is missing, a quarter width (the mean for centres uniformly inside the boundary's half-width).
  const double extent[3] = {std::abs(n_grid.x) * volume.spacing.x,
                            std::abs(n_grid.y) * volume.spacing.y,
                            std::abs(n_grid.z) * volume.spacing.z};
  const double width = extent[0] + extent[1] + extent[2];
  double t = 0.25;
  if (oriented) {
    if (has_intensity) {
      const double i_c = data[i + volume.dims[0] * (j + volume.dims[1] * k)];
      const double i_sub =
          inside_intensity(volume, label, i, j, k, n_grid, width, i_in, i_out, plateaus);
      if (distinct_intensities(i_sub, i_out)) {
        t = box_offset((i_c - i_out) / (i_sub - i_out), extent) / width;
      }
    } else {
      // The block spans about one coarsest spacing each side on every axis, so that on thick
      // slices it is physically near-isotropic (7x7x3 voxels at 1/1/2.5 and at 1/1/5, capped at
      // 3 each side to bound the cost), not 3x3x3 voxels that reach 2.5-5x farther across the
      // slices. Silhouettes.FollowTheSubVoxelSurface, label-only, 2026-12-24: 0.036-0.113 mm at
      // 1/1/2.5 (0.187-0.212 with 3x3x3) and 0.273-0.474 at 1/1/5 (0.515-0.629), 0.273-0.356
      // since a one-slice layer is oriented by the faced material (above). It reaches two finest
      // spacings at least, 5x5x5 on isotropic grids: with 3x3x3 there the block's fraction, in
      // steps of 1/27, left the silhouettes label-only at 0.057-0.070 mm at 1/1/1 and
      // 0.113-0.115 voxel at 0.5/0.5/0.5, and with 5x5x5 they are -0.011 to +0.011 mm and
      // 0.053-0.064 voxel (2026-12-25; the label-only normals test's mean error at 1/1/1 1.82 ->
      // 2.01 degrees, the isotropic balls' stage 1, BM_SurfaceDeterminationLabels/3/, 439-440
      // -> 466-469 ms on one thread with the day's other changes). The cap bounds the loop at 147
      // mask reads a label-only surface voxel (27 with 3x3x3; uncapped, 0.9/0.9/5 would take
      // 13x13x3 = 507 for 0.206-0.255 mm at 1/1/5). Stage 1 whole on the head's labels at 0.7/0.7/5
      // (BM_SurfaceDetermination/4, bsr_core_bench), two alternating runs of each: 814/748 ms on
      // one thread and 405/410 on two, against 723/782 and 428/361 with 3x3x3, about 4 %
      // (2026-12-24).
      double sum = 0.0;
      int count = 0;
      const int rx = kern.mask_block[0], ry = kern.mask_block[1], rz = kern.mask_block[2];
      for (int dz = -rz; dz <= rz; ++dz) {
        for (int dy = -ry; dy <= ry; ++dy) {
          for (int dx = -rx; dx <= rx; ++dx) {
            const std::int64_t x = std::clamp<std::int64_t>(i + dx, 0, volume.dims[0] - 1);
            const std::int64_t y = std::clamp<std::int64_t>(j + dy, 0, volume.dims[1] - 1);
            const std::int64_t z = std::clamp<std::int64_t>(k + dz, 0, volume.dims[2] - 1);
            sum += inside(x + volume.dims[0] * (y + volume.dims[1] * z));
            ++count;
          }
        }
      }
      // The fraction of the block inside, whose extents along n are (2 r + 1) times the
      // voxel's.
      const double block[3] = {(2 * rx + 1) * extent[0], (2 * ry + 1) * extent[1],
                               (2 * rz + 1) * extent[2]};
      t = box_offset(sum / count, block) / width;
    }
  }
  // The centre is inside (labels are by majority), so the surface is not behind it.
  t = std::clamp(t, 0.0, 0.5);
  offset_out = static_cast<float>(t * width);
  // A layer one voxel thick shades by its sheet's normal (layer_normal); the sub-voxel offset
  // above stays the gradient's, along its direction.
  glm::dvec3 sheet;
  if (one_voxel_layer(volume, kern.layer, label, i, j, k) &&
      layer_normal(volume, kern.layer, label, i, j, k, sheet)) {
    n_shade = sheet;
  }
  normal_out = encode_normal(to_world * n_shade, encoding);
}

}  // namespace

// One parallel region for every request, in the grid's slice order: the work items are runs
// of one slice's voxels, every request's in it (each set is sorted by linear index, so a
// slice's voxels of a set are one range), of at most kItemVoxels each. The voxels are then
// visited in nearly the grid's order whatever the label count, and an item's stencils read
// the same few slices. Taken substance by substance, 365 balls took 1.48-1.53x the time of the
// same balls under 3 labels on one thread (each ball's stencils reading its own short rows,
// far apart); in slice order 1.00x, the 365 balls 367-368 ms against 550-557
// (BM_SurfaceDeterminationLabels/365/1, bsr_core_bench, alternating runs, 2026-12-24). 365 small
// substances cost one barrier, not 365, and two threads share a single large substance, or a grid
// of a few large slices, as evenly as many small ones. Each voxel's result depends on nothing but
// the volume, so the bits depend on neither the thread count nor the order.
void compute_normals(const Volume& volume, const NormalRequest* requests, std::size_t count,
                     NormalEncoding encoding, bool curvature, int threads,
                     std::vector<double>& plateaus) {
  assert(count == 0 || requests != nullptr);
  constexpr std::size_t kItemVoxels = 4096;
  // Kernels per surface character, built once for all the requests that share it.
  constexpr std::size_t kCharacters = 3;
  std::vector<BoundKernels> kernels(kCharacters);
  bool bound[kCharacters] = {false, false, false};
  struct Range {
    std::size_t request, begin, end, z;
  };
  const auto nz = static_cast<std::size_t>(volume.dims[2]);
  // Every request's ranges of one slice and at most kItemVoxels, request by request; then
  // counting-sorted by slice (`at[z]`: slice z's first), request order kept within a slice.
  std::vector<Range> ranges;
  std::vector<std::size_t> at(nz + 1, 0);
  for (std::size_t r = 0; r < count; ++r) {
    const NormalRequest& q = requests[r];
    assert(q.set != nullptr);
    const auto c = static_cast<std::size_t>(q.character);
    assert(c < kCharacters);
    if (!bound[c]) {
      kernels[c] = bind_kernels(volume, q.character);
      bound[c] = true;
    }
    const std::vector<VoxelPos>& pos = q.set->pos;
    const std::size_t n = pos.size();
    q.set->normal.resize(n);
    q.set->plane.resize(n);
    q.set->unit_normal.resize(n);
    // A range ends where the slice does, found by bisection in the next kItemVoxels (the set
    // is sorted by z), not by reading every voxel's position on one thread.
    for (std::size_t b = 0; b < n;) {
      const std::size_t z = pos[b].z;
      const auto window_end =
          pos.begin() + static_cast<std::ptrdiff_t>(std::min(n, b + kItemVoxels));
      const std::size_t e = static_cast<std::size_t>(
          std::partition_point(pos.begin() + static_cast<std::ptrdiff_t>(b), window_end,
                               [z](const VoxelPos& p) { return p.z == z; }) -
          pos.begin());
      assert(e > b && (e == n || pos[e].z >= z));
      ranges.push_back({r, b, e, z});
      ++at[z + 1];
      b = e;
    }
  }
  for (std::size_t z = 0; z < nz; ++z) at[z + 1] += at[z];
  std::vector<Range> by_slice(ranges.size());
  for (const Range& rg : ranges) by_slice[at[rg.z]++] = rg;  // at[z] ends as slice z + 1's first
  // The items: consecutive ranges of one slice, closed where the slice changes or the next
  // range would take the item past kItemVoxels. item_first[k] is item k's first range.
  std::vector<std::size_t> item_first;
  std::size_t item_voxels = 0;
  for (std::size_t i = 0; i < by_slice.size(); ++i) {
    const std::size_t size = by_slice[i].end - by_slice[i].begin;
    if (i == 0 || by_slice[i].z != by_slice[i - 1].z || item_voxels + size > kItemVoxels) {
      item_first.push_back(i);
      item_voxels = 0;
    }
    item_voxels += size;
  }
  item_first.push_back(by_slice.size());
  if (plateaus.empty() && volume.has_intensity()) plateaus = interior_means(volume, threads);
  // Gradients are per grid axis; in the world they transform with the inverse transpose of
  // the direction matrix (the identity's own transpose when it is orthonormal).
  const glm::dmat3 to_world = glm::transpose(glm::inverse(volume.direction));
  const auto items = static_cast<std::int64_t>(item_first.size() - 1);
  // The ramp fit's scratch per thread, for the largest kernel bound.
  std::size_t taps = 0;
  for (std::size_t c = 0; c < kCharacters; ++c) {
    if (bound[c]) taps = std::max(taps, kernels[c].ramp.taps.size());
  }
  const NormalDecoder decode(encoding);
#pragma omp parallel num_threads(threads)
  {
    std::vector<double> scratch(4 * taps);
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t k = 0; k < items; ++k) {
      const auto item = static_cast<std::size_t>(k);
      for (std::size_t i = item_first[item]; i < item_first[item + 1]; ++i) {
        const Range& rg = by_slice[i];
        const NormalRequest& q = requests[rg.request];
        const BoundKernels& kern = kernels[static_cast<std::size_t>(q.character)];
        SurfaceSet& set = *q.set;
        for (std::size_t v = rg.begin; v < rg.end; ++v) {
          const VoxelPos& p = set.pos[v];
          normal_of_voxel(volume, kern, to_world, encoding, q.label, p.x, p.y, p.z, plateaus,
                          scratch.data(), set.normal[v], set.plane[v].offset_mm);
          set.unit_normal[v] = decode(set.normal[v]);
        }
      }
    }
    // Every normal is known past the loop's barrier: the curvatures read the neighbours'. A
    // Box footprint never reads them, and skips them: on the 256^3 head stage 1 takes 304-308
    // ms for a Box renderer against 375-380 for a Surface one on one thread, 166-175 against
    // 198-232 on two (BM_SurfaceDetermination/0/1/ against /0/0/, three runs, 2026-12-25).
    if (curvature) {
#pragma omp for schedule(dynamic, 1)
      for (std::int64_t k = 0; k < items; ++k) {
        const auto item = static_cast<std::size_t>(k);
        for (std::size_t i = item_first[item]; i < item_first[item + 1]; ++i) {
          const Range& rg = by_slice[i];
          estimate_curvature(volume, *requests[rg.request].set, rg.begin, rg.end);
        }
      }
    }
  }
}

}  // namespace bsr::detail
