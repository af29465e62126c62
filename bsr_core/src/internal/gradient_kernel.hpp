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
// no longer changes. On exact box-sampled planes (the stress suite's grid floor, 600 random
// planes) it measured mean / 95th-percentile error 0.31 / 0.99 degrees at z/x 5 with 7x7x3
// taps (ZH 3x3x3: 4.55 / 8.86) and 0.45 / 2.88 at z/x 8 with 9x9x3 (ZH: 7.25 / 15.08).
//
// The neighbourhood reaches half the coarsest spacing along every axis, and one voxel more
// along the finer ones (RampFit::for_spacing): 9x9x3 at 1/1/5, 11x11x3 at 1/1/8.
struct RampFit {
  struct Tap {
    std::array<int, 3> offset;
    glm::dvec3 q;  // the tap's offset in mm along the grid axes
  };
  std::vector<Tap> taps;  // the centre included
  int radius[3] = {1, 1, 1};
  static constexpr int kMaxIterations = 8;

  static RampFit for_spacing(const glm::dvec3& spacing);

  // The fitted gradient (per mm, grid axes) at voxel (i, j, k), from the stencil's estimate
  // g0 and the plateaus lo < hi; the last solution when the samples leave the fit singular.
  // Samples outside the grid clamp to it. `values` is scratch of taps.size().
  template <typename Sample>
  glm::dvec3 apply(const std::int64_t dims[3], std::int64_t i, std::int64_t j, std::int64_t k,
                   Sample&& sample, double lo, double hi, const glm::dvec3& g0,
                   double* values) const {
    assert(lo < hi);
    const std::int64_t sy = dims[0], sz = dims[0] * dims[1];
    const std::size_t n = taps.size();
    for (std::size_t t = 0; t < n; ++t) {
      const auto& o = taps[t].offset;
      const std::int64_t x = std::clamp<std::int64_t>(i + o[0], 0, dims[0] - 1);
      const std::int64_t y = std::clamp<std::int64_t>(j + o[1], 0, dims[1] - 1);
      const std::int64_t z = std::clamp<std::int64_t>(k + o[2], 0, dims[2] - 1);
      values[t] = std::clamp(sample(x + y * sy + z * sz), lo, hi);
    }
    double a = values[n / 2];  // the centre tap (taps are listed in raster order)
    glm::dvec3 g = g0;
    for (int it = 0; it < kMaxIterations; ++it) {
      // The normal equations M x = r of x = (a, g), over the samples that count.
      double m[4][4] = {}, r[4] = {};
      for (std::size_t t = 0; t < n; ++t) {
        const glm::dvec3& q = taps[t].q;
        const double v = values[t];
        const double pred = a + glm::dot(g, q);
        if ((v <= lo && pred <= lo) || (v >= hi && pred >= hi)) continue;
        const double f[4] = {1.0, q.x, q.y, q.z};
        for (int u = 0; u < 4; ++u) {
          r[u] += f[u] * v;
          for (int w = u; w < 4; ++w) m[u][w] += f[u] * f[w];
        }
      }
      for (int u = 0; u < 4; ++u) {
        for (int w = 0; w < u; ++w) m[u][w] = m[w][u];
      }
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
