#pragma once
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "bsr/substance.hpp"

namespace bsr::detail {

// A gradient operator as a list of taps: g = sum_t coeff_t * f(p + offset_t).
struct GradientKernel {
  struct Tap {
    std::array<int, 3> offset;
    glm::dvec3 coeff;
  };
  int radius = 1;
  std::vector<Tap> taps;

  static GradientKernel zucker_hummel(int radius, const glm::dvec3& spacing);
  static GradientKernel central_difference(const glm::dvec3& spacing);
  // A Gaussian-weighted gradient over an ellipsoidal neighbourhood (gradient.cpp), exact on
  // a ramp; sigma in voxels of the finest spacing.
  static GradientKernel gaussian(double sigma_voxels, const glm::dvec3& spacing);
  // The intensity operator of a surface character: central difference, ZH 3x3x3, ZH 5x5x5.
  static GradientKernel for_character(SurfaceCharacter character, const glm::dvec3& spacing);
  // The operator for a substance's binary mask (label-only volumes, flat intensities): a
  // Gaussian gradient of sigma 1, 1.5 and 2 voxels for rough, normal and smooth.
  static GradientKernel for_mask(SurfaceCharacter character, const glm::dvec3& spacing);

  // The taps' offsets as linear indices into a grid of `dims` (x fastest), in tap order: the
  // interior fast path of apply() with them skips three multiplies per tap.
  std::vector<std::int64_t> linear_offsets(const std::int64_t dims[3]) const {
    std::vector<std::int64_t> out;
    out.reserve(taps.size());
    for (const Tap& t : taps) {
      out.push_back(t.offset[0] + dims[0] * (t.offset[1] + dims[1] * t.offset[2]));
    }
    return out;
  }

  // Interior voxels take the fast path; near the border samples clamp to the grid. `linear`
  // is linear_offsets(dims) or null. The sum runs in tap order either way, so both paths
  // give the same bits.
  template <typename Sample>
  glm::dvec3 apply(const std::int64_t dims[3], std::int64_t i, std::int64_t j, std::int64_t k,
                   Sample&& sample, const std::int64_t* linear = nullptr) const {
    const std::int64_t sx = 1;
    const std::int64_t sy = dims[0];
    const std::int64_t sz = dims[0] * dims[1];
    glm::dvec3 g(0.0);
    const bool interior = i >= radius && j >= radius && k >= radius && i + radius < dims[0] &&
                          j + radius < dims[1] && k + radius < dims[2];
    if (interior) {
      const std::int64_t base = i * sx + j * sy + k * sz;
      if (linear != nullptr) {
        for (std::size_t t = 0; t < taps.size(); ++t) {
          g += taps[t].coeff * sample(base + linear[t]);
        }
        return g;
      }
      for (const Tap& t : taps) {
        g += t.coeff * sample(base + t.offset[0] * sx + t.offset[1] * sy + t.offset[2] * sz);
      }
      return g;
    }
    for (const Tap& t : taps) {
      const std::int64_t x = std::clamp<std::int64_t>(i + t.offset[0], 0, dims[0] - 1);
      const std::int64_t y = std::clamp<std::int64_t>(j + t.offset[1], 0, dims[1] - 1);
      const std::int64_t z = std::clamp<std::int64_t>(k + t.offset[2], 0, dims[2] - 1);
      g += t.coeff * sample(x * sx + y * sy + z * sz);
    }
    return g;
  }
};

// A gradient for thick slices: the censored least-squares fit of a clamped linear ramp.
//
// A partial-volume image of a planar boundary is the boundary's step box-filtered by each
// voxel, so it depends on the signed distance s = n . x alone: I = F(s), rising from the
// outside's plateau lo to the inside's hi over the width sum_k h_k |n_k| (F is the
// distribution of the box's projection onto n). A difference operator over a fixed stencil
// reads samples on the plateaus where the ramp is narrower than the stencil: with slices
// h_z = 5 mm apart, ZH 3x3x3's z difference spans 10 mm across a ramp of 5 |n_z| + |n_x| +
// |n_y| mm, saturates, and tilts the normal toward the slices (the stress suite's "grid
// floor": 4.6 degrees mean, 8.9 at the 95th percentile on exact planes at z/x 5).
//
// The fit models the neighbourhood as I(c + q) = clamp(a + g . q, lo, hi) and finds a and g
// by least squares in which a sample on a plateau counts only where the model disagrees with
// it (censored regression): a sample at or below lo constrains a + g . q to be at most lo and
// adds the residual lo - (a + g . q) only when it is not, and likewise at hi. Each
// iteration solves the 4x4 normal equations of the samples that count; the set changes
// from the stencil's estimate to the ramp's, and it stops when the set (so the solution)
// no longer changes. On box-sampled planes (Normals.ThickSlicesFollowABoxSampledPlane, every
// surface voxel away from the border) it errs by 0.45 / 1.13 degrees (mean / 95th
// percentile) at z/x 5 and 0.57 / 1.80 at z/x 8, against 7.7 / 18.5 and 12.2 / 25.8 for ZH
// 3x3x3 alone.
//
// The neighbourhood reaches half the coarsest spacing along every axis, and one voxel more
// along the finer ones, with at most five samples per axis (RampFit::for_spacing): 4 mm in
// plane at 1/1/5, 5 mm at 1/1/8, one slice either way.
struct RampFit {
  struct Tap {
    std::array<int, 3> offset;
    glm::dvec3 q;  // the tap's offset in mm along the grid axes
  };
  std::vector<Tap> taps;             // the centre included, at taps[centre]
  std::vector<std::int64_t> linear;  // the taps' offsets as linear indices of the grid
  std::size_t centre = 0;
  int radius[3] = {1, 1, 1};
  static constexpr int kMaxIterations = 8;

  static RampFit for_spacing(const glm::dvec3& spacing, const std::int64_t dims[3]);

  // The fitted gradient (per mm, grid axes) at voxel (i, j, k), from the stencil's estimate
  // g0 and the plateaus lo < hi; the last solution when the samples leave the fit singular.
  // Samples outside the grid clamp to it; sample(index, tap) gives the value of tap number
  // `tap` at the grid's linear index. `scratch` holds 4 taps.size() values.
  template <typename Sample>
  glm::dvec3 apply(const std::int64_t dims[3], std::int64_t i, std::int64_t j, std::int64_t k,
                   Sample&& sample, double lo, double hi, const glm::dvec3& g0,
                   double* scratch) const {
    assert(lo < hi);
    const std::int64_t sy = dims[0], sz = dims[0] * dims[1];
    const std::size_t n = taps.size();
    const bool interior = i >= radius[0] && j >= radius[1] && k >= radius[2] &&
                          i + radius[0] < dims[0] && j + radius[1] < dims[1] &&
                          k + radius[2] < dims[2];
    const std::int64_t base = i + j * sy + k * sz;
    // The samples inside the ramp always count: their sums are taken once. Those on a plateau
    // (clamped to it) count only where the model leaves the plateau, so each iteration looks
    // at them alone.
    Sums fixed;
    double* const plateau = scratch;  // per plateau sample: its q (3 values) and its value
    std::size_t plateaus = 0;
    double centre_value = 0.0;
    for (std::size_t t = 0; t < n; ++t) {
      double v;
      if (interior) {
        v = sample(base + linear[t], t);
      } else {
        const auto& o = taps[t].offset;
        const std::int64_t x = std::clamp<std::int64_t>(i + o[0], 0, dims[0] - 1);
        const std::int64_t y = std::clamp<std::int64_t>(j + o[1], 0, dims[1] - 1);
        const std::int64_t z = std::clamp<std::int64_t>(k + o[2], 0, dims[2] - 1);
        v = sample(x + y * sy + z * sz, t);
      }
      v = std::clamp(v, lo, hi);
      if (t == centre) centre_value = v;
      if (v <= lo || v >= hi) {
        double* const out = plateau + 4 * plateaus;
        out[0] = taps[t].q.x;
        out[1] = taps[t].q.y;
        out[2] = taps[t].q.z;
        out[3] = v;
        ++plateaus;
        continue;
      }
      fixed.add(taps[t].q, v);
    }
    double a = centre_value;
    glm::dvec3 g = g0;
    for (int it = 0; it < kMaxIterations; ++it) {
      // The normal equations M x = r of x = (a, g), over the samples that count (sums of
      // scalars, so that they stay in registers).
      Sums sums = fixed;
      for (std::size_t p = 0; p < plateaus; ++p) {
        const double* const at = plateau + 4 * p;
        const glm::dvec3 q(at[0], at[1], at[2]);
        const double v = at[3];
        const double pred = a + g.x * q.x + g.y * q.y + g.z * q.z;
        if ((v <= lo && pred <= lo) || (v >= hi && pred >= hi)) continue;
        sums.add(q, v);
      }
      double m[4][4] = {{sums.n, sums.x, sums.y, sums.z},
                        {sums.x, sums.xx, sums.xy, sums.xz},
                        {sums.y, sums.xy, sums.yy, sums.yz},
                        {sums.z, sums.xz, sums.yz, sums.zz}};
      double r[4] = {sums.v, sums.vx, sums.vy, sums.vz};
      double x[4];
      if (!solve4(m, r, x)) break;  // keep the last solution
      const glm::dvec3 next(x[1], x[2], x[3]);
      if (x[0] == a && next == g) break;  // the same samples counted again
      a = x[0];
      g = next;
    }
    return g;
  }

 private:
  // The sums of the normal equations of a + g . q = v over the samples added.
  struct Sums {
    double n = 0, x = 0, y = 0, z = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
    double v = 0, vx = 0, vy = 0, vz = 0;
    void add(const glm::dvec3& q, double s) {
      n += 1.0;
      x += q.x;
      y += q.y;
      z += q.z;
      xx += q.x * q.x;
      xy += q.x * q.y;
      xz += q.x * q.z;
      yy += q.y * q.y;
      yz += q.y * q.z;
      zz += q.z * q.z;
      v += s;
      vx += s * q.x;
      vy += s * q.y;
      vz += s * q.z;
    }
  };
  // Gaussian elimination with partial pivoting; false when m is (near) singular.
  static bool solve4(double m[4][4], double r[4], double x[4]) {
    for (int c = 0; c < 4; ++c) {
      int p = c;
      for (int row = c + 1; row < 4; ++row) {
        if (std::abs(m[row][c]) > std::abs(m[p][c])) p = row;
      }
      if (!(std::abs(m[p][c]) > 1e-12)) return false;
      if (p != c) {
        for (int w = 0; w < 4; ++w) std::swap(m[c][w], m[p][w]);
        std::swap(r[c], r[p]);
      }
      for (int row = c + 1; row < 4; ++row) {
        const double f = m[row][c] / m[c][c];
        for (int w = c; w < 4; ++w) m[row][w] -= f * m[c][w];
        r[row] -= f * r[c];
      }
    }
    for (int c = 3; c >= 0; --c) {
      double s = r[c];
      for (int w = c + 1; w < 4; ++w) s -= m[c][w] * x[w];
      x[c] = s / m[c][c];
    }
    return true;
  }
};

}  // namespace bsr::detail
