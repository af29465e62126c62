#include "bsr/gradient.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <mutex>
#include <vector>

#include "bsr/error.hpp"
#include "internal/gradient_kernel.hpp"

namespace bsr {

namespace detail {

namespace {

// The operator over the box of half-extents rad with tap weights weight(dx, dy, dz) (0 leaves
// a tap out), normalised per axis as zucker_hummel's comment derives, so that a ramp gives
// its gradient exactly. Along axis a the taps lie at multiples of step[a] (1: every voxel);
// rad[a] is a multiple of step[a].
template <typename Weight>
GradientKernel weighted_taps(const int rad[3], const int step[3], const glm::dvec3& spacing,
                             Weight&& weight) {
  assert(rad[0] % step[0] == 0 && rad[1] % step[1] == 0 && rad[2] % step[2] == 0);
  GradientKernel k;
  k.radius = std::max({rad[0], rad[1], rad[2]});
  glm::dvec3 denom(0.0);
  std::vector<std::array<int, 3>> offsets;
  std::vector<double> weights;
  for (int dz = -rad[2]; dz <= rad[2]; dz += step[2]) {
    for (int dy = -rad[1]; dy <= rad[1]; dy += step[1]) {
      for (int dx = -rad[0]; dx <= rad[0]; dx += step[0]) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const double w = weight(dx, dy, dz);
        if (!(w > 0.0)) continue;
        offsets.push_back({dx, dy, dz});
        weights.push_back(w);
        // The squares in double (exact below 2^53, so the same values as in int before): a
        // strided reach (gaussian) may be a million voxels, whose square no int holds (UBSan,
        // 1000/1000/0.001 mm).
        const glm::dvec3 squares(static_cast<double>(dx) * dx, static_cast<double>(dy) * dy,
                                 static_cast<double>(dz) * dz);
        denom += w * squares * spacing;
      }
    }
  }
  for (std::size_t t = 0; t < offsets.size(); ++t) {
    const auto& o = offsets[t];
    k.taps.push_back({o, weights[t] * glm::dvec3(o[0], o[1], o[2]) / denom});
  }
  return k;
}

}  // namespace

// Zucker-Hummel style operators of radius R over the (2R+1)^3 neighbourhood. Each tap d
// carries the basis d/|d| of ZH, i.e. weight w_d = 1/|S d| on d_k for component k, where S
// scales by the spacing so distances are physical. Component k is then
//   g_k = sum_d w_d d_k I(p + d) / (s_k sum_d w_d d_k^2),
// which on a ramp I = a . (S x) gives exactly a_k: the symmetric sums of w_d d_k and
// w_d d_k d_j (j != k) vanish. Without the per-axis denominator an anisotropic grid tilts
// every normal toward the fine axes (about 19 degrees on 1/1/2.5 for 3x3x3).
GradientKernel GradientKernel::zucker_hummel(int radius, const glm::dvec3& spacing) {
  const int rad[3] = {radius, radius, radius};
  const int step[3] = {1, 1, 1};
  return weighted_taps(rad, step, spacing, [&spacing](int dx, int dy, int dz) {
    return 1.0 / glm::length(spacing * glm::dvec3(dx, dy, dz));
  });
}

// A Gaussian-weighted least-squares gradient over an ellipsoidal neighbourhood: taps d with
// q = S d / sigma, |q| <= 2.5, weighted w_d = exp(-|q|^2 / 2) and normalised per axis as
// zucker_hummel's, so a ramp gives its gradient exactly. Unlike ZH's cube, the support and
// weights are (near) rotation-invariant, which is what a binary mask's staircase needs:
// its normals come from the mask's shape over a few voxels, not from the cube's corners.
// sigma is sigma_voxels times the finest spacing, widened on thick slices to half the
// coarsest spacing (a thick-slice mask's staircase steps that far in plane, and the operator
// must span the step to average it), and at least 0.7 of each axis's own spacing, so a
// thick-slice axis keeps its nearest neighbours. Measured on the label-only head phantom
// (1/1/1, 6 views, 256x256): mean normal error 2.26 deg at sigma 1.5 voxels, against 5.00
// with the 5x5x5 ZH operator; the gyrified cortex 8.9 against 11.8. A wider reach (3 sigma)
// gained 0.2 deg for 1.7x the taps. At 1/1/5 (Normals.LabelOnlyVolumesGetSmoothMaskNormals):
// 14.21 with ZH, 11.43 at sigma 1.5, 8.61 widened to 2.5 (8.28 at 3.5, for twice the taps).
//
// The reach in voxels grows with the grid's anisotropy (1.25 z/x voxels in plane), so a file
// may ask for any number of taps by its spacings alone: 1000/0.001/1 mm asked for 2.5 million
// a row, and an 8^3 volume took minutes and gigabytes before its first normal. Beyond
// kMaxSteps taps either side of the centre an axis is sampled every step voxels instead, the
// fit's reach kept (as RampFit samples its reach): the least squares stays exact on a ramp,
// and every grid up to z/x 10 (rad <= 12) keeps every voxel's tap and its bits.
GradientKernel GradientKernel::gaussian(double sigma_voxels, const glm::dvec3& spacing) {
  assert(sigma_voxels > 0.0);
  assert(spacing.x > 0.0 && spacing.y > 0.0 && spacing.z > 0.0);
  constexpr double kReach = 2.5, kAxisFloor = 0.7;
  constexpr int kMaxSteps = 12;
  const double finest = std::min({spacing.x, spacing.y, spacing.z});
  const double coarsest = std::max({spacing.x, spacing.y, spacing.z});
  const double width = std::max(sigma_voxels * finest, 0.5 * coarsest);
  glm::dvec3 sigma;
  int rad[3], step[3];
  for (int a = 0; a < 3; ++a) {
    sigma[a] = std::max(width, kAxisFloor * spacing[a]);
    // In double until it is known to fit an int: the reach of 1e-10 mm voxels does not.
    const double reach = std::min(std::floor(kReach * sigma[a] / spacing[a]), 1e9);
    const int r = std::max(1, static_cast<int>(reach));
    step[a] = (r + kMaxSteps - 1) / kMaxSteps;
    rad[a] = r / step[a] * step[a];
  }
  return weighted_taps(rad, step, spacing, [&](int dx, int dy, int dz) {
    const glm::dvec3 q = spacing * glm::dvec3(dx, dy, dz) / sigma;
    const double r2 = glm::dot(q, q);
    return r2 > kReach * kReach ? 0.0 : std::exp(-0.5 * r2);
  });
}

GradientKernel GradientKernel::central_difference(const glm::dvec3& spacing) {
  GradientKernel k;
  k.radius = 1;
  for (int a = 0; a < 3; ++a) {
    std::array<int, 3> plus{0, 0, 0};
    std::array<int, 3> minus{0, 0, 0};
    plus[a] = 1;
    minus[a] = -1;
    glm::dvec3 c(0.0);
    c[a] = 1.0 / (2.0 * spacing[a]);
    k.taps.push_back({plus, c});
    k.taps.push_back({minus, -c});
  }
  return k;
}

RampFit RampFit::for_spacing(const glm::dvec3& spacing, const std::int64_t dims[3]) {
  RampFit f;
  const double coarsest = std::max({spacing.x, spacing.y, spacing.z});
  // Per axis kSamples offsets spread evenly over [-r, r]: the fit needs the reach more than
  // every voxel within it. Measured on Normals.ThickSlicesFollowABoxSampledPlane and
  // BM_SurfaceDetermination/3 (512x512x40 at 0.7/0.7/5, 2 threads, 2026-12-21): 5 per axis
  // 0.45 / 1.13 degrees at z/x 5 and 0.57 / 1.80 at z/x 8 in 0.66-0.76 s; 7 per axis 0.43 /
  // 1.04 and 0.53 / 1.80 in 1.05 s; 9 (every voxel at 1/1/5) 0.42 / 0.89 and 0.48 / 1.33 in
  // 1.66 s; ZH 3x3x3 alone 84 ms.
  constexpr int kSamples = 5;
  std::vector<int> along[3];
  for (int a = 0; a < 3; ++a) {
    // Half the coarsest spacing, and one voxel more along the finer axes: measured on the
    // stress suite's anisotropy case (50 views of the head phantom), the extra voxel took the
    // 95th percentile at z/x 5 from 15.3 to 13.2 degrees and at z/x 8 from 8.6 to 6.6 (every
    // voxel sampled, as the fit was first built).
    const double finer = spacing[a] < coarsest ? 1.0 : 0.0;
    // In double until it fits an int (the taps are kSamples per axis whatever the reach).
    const int r = std::max(
        1, static_cast<int>(std::min(std::ceil(0.5 * coarsest / spacing[a] + finer - 1e-9), 1e9)));
    f.radius[a] = r;
    for (int step = 0; step < kSamples; ++step) {
      const double t = -1.0 + 2.0 * step / (kSamples - 1);
      const int o = static_cast<int>(std::lround(t * r));
      if (along[a].empty() || along[a].back() != o) along[a].push_back(o);
    }
  }
  for (const int dz : along[2]) {
    for (const int dy : along[1]) {
      for (const int dx : along[0]) {
        if (dx == 0 && dy == 0 && dz == 0) f.centre = f.taps.size();
        f.taps.push_back({{dx, dy, dz}, spacing * glm::dvec3(dx, dy, dz)});
        f.linear.push_back(dx + dims[0] * (dy + dims[1] * dz));
      }
    }
  }
  return f;
}

GradientKernel GradientKernel::for_character(SurfaceCharacter character,
                                             const glm::dvec3& spacing) {
  switch (character) {
    case SurfaceCharacter::Rough:
      return central_difference(spacing);
    case SurfaceCharacter::Normal:
      return zucker_hummel(1, spacing);
    case SurfaceCharacter::Smooth:
      return zucker_hummel(2, spacing);
  }
  throw Error("gradient: unknown surface character");
}

GradientKernel GradientKernel::for_mask(SurfaceCharacter character, const glm::dvec3& spacing) {
  switch (character) {
    case SurfaceCharacter::Rough:
      return gaussian(1.0, spacing);
    case SurfaceCharacter::Normal:
      return gaussian(1.5, spacing);
    case SurfaceCharacter::Smooth:
      return gaussian(2.0, spacing);
  }
  throw Error("gradient: unknown surface character");
}

}  // namespace detail

glm::dvec3 intensity_gradient(const Volume& volume, std::int64_t i, std::int64_t j, std::int64_t k,
                              SurfaceCharacter character) {
  if (!volume.has_intensity()) throw Error("gradient: the volume has no intensities");
  const auto kernel = detail::GradientKernel::for_character(character, volume.spacing);
  const float* data = volume.intensity.data();
  return kernel.apply(volume.dims, i, j, k,
                      [data](std::int64_t idx) { return static_cast<double>(data[idx]); });
}

}  // namespace bsr
