// The sub-voxel surface plane's offset from the partial-volume fraction of a voxel box
// (stage 1, surface_stage.cpp): the exact inverse of the box's distribution along the normal.
#include "internal/box_offset.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace bsr::detail {

namespace {

// The box's extents along the normal in decreasing order, a0 >= a1 >= a2, and their sum w.
struct BoxExtents {
  double a[3];
  double w;
};
BoxExtents sorted_extents(const double a_in[3]) {
  BoxExtents e{{a_in[0], a_in[1], a_in[2]}, 0.0};
  double* a = e.a;
  if (a[0] < a[1]) std::swap(a[0], a[1]);
  if (a[1] < a[2]) std::swap(a[1], a[2]);
  if (a[0] < a[1]) std::swap(a[0], a[1]);
  e.w = a[0] + a[1] + a[2];
  return e;
}

// The offsets that need no distribution: a box of no width, and whole or empty boxes (a
// surface voxel wholly of its substance is common: a boundary between two substances of
// equal intensity, or a voxel just inside a partial one), which end at the box's faces;
// there the fraction's density vanishes and Newton's steps would crawl. False where f is
// strictly inside (0, 1) and w > 0.
bool offset_at_faces(double f, double w, double& offset) {
  if (!(w > 0.0)) {
    offset = 0.0;
  } else if (!(f > 0.0)) {
    offset = -0.5 * w;
  } else if (!(f < 1.0)) {
    offset = 0.5 * w;
  } else {
    return false;
  }
  return true;
}

// The offset from a box's centre, along a unit normal n, of the plane n . x = delta that leaves
// the fraction f of the box on its inner side (n . x <= delta). a[k] = h_k |n_k|, the box's
// extents projected onto n. With u uniform in the box, n . u is the sum of three uniform
// variables on [-a_k / 2, a_k / 2], so the fraction is their sum's distribution: with
// x = delta + (a0 + a1 + a2) / 2,
//   F(x) = sum over corners e in {0,1}^3 of (-1)^|e| max(0, x - e . a)^3 / (6 a0 a1 a2),
// the box's volume below the plane by inclusion and exclusion over its corners, and its
// density F'(x) the same sum of squares over 2 a0 a1 a2 (one or two extents near zero drop
// their dimension). The linear model delta = (f - 1/2) w, w = a0 + a1 + a2, that this
// replaces is F's inverse only for an axis-aligned normal; along a diagonal the distribution
// is bell-shaped, and for f = 0.9 the line put the plane 0.69 mm out of a 1 mm voxel against
// the true 0.37, so every trimmed silhouette was too large. F is increasing, so Newton's
// steps from the line's guess, kept inside a bisection bracket, converge in a few iterations
// (to 1e-7 of the fraction, far below an intensity's own resolution).
double box_offset_exact(double f, const double a_in[3]) {
  const BoxExtents box = sorted_extents(a_in);
  const double* a = box.a;
  const double w = box.w;
  if (double at_faces = 0.0; offset_at_faces(f, w, at_faces)) return at_faces;
  const int dims = a[2] > 1e-4 * w ? 3 : (a[1] > 1e-4 * w ? 2 : 1);
  if (dims == 1) return (f - 0.5) * a[0];
  // The corners' offsets e . a and signs (-1)^|e|, once; then each step is branch-free.
  static constexpr double sign[8] = {1, -1, -1, 1, -1, 1, 1, -1};
  double corner[8];
  for (int e = 0; e < 8; ++e) {
    corner[e] = (e & 1) * a[0] + ((e >> 1) & 1) * a[1] + ((e >> 2) & 1) * a[2];
  }
  const double inv_volume =
      dims == 3 ? 1.0 / (6.0 * a[0] * a[1] * a[2]) : 1.0 / (2.0 * a[0] * a[1]);
  const double slope = dims == 3 ? 3.0 : 2.0;  // d/dx of at^3 is 3 at^2, of at^2 is 2 at
  double lo = 0.0, hi = w, x = f * w;
  for (int it = 0; it < 40; ++it) {
    double value = 0.0, density = 0.0;
    if (dims == 3) {
      for (int e = 0; e < 8; ++e) {
        const double at = std::max(0.0, x - corner[e]);
        const double sq = sign[e] * at * at;
        value += sq * at;
        density += sq;
      }
    } else {
      for (int e = 0; e < 4; ++e) {
        const double at = std::max(0.0, x - corner[e]);
        value += sign[e] * at * at;
        density += sign[e] * at;
      }
    }
    value *= inv_volume;
    density *= slope * inv_volume;
    const double err = value - f;
    if (std::abs(err) < 1e-7) break;
    (err < 0.0 ? lo : hi) = x;
    const double next = density > 0.0 ? x - err / density : lo - 1.0;
    x = next > lo && next < hi ? next : 0.5 * (lo + hi);
  }
  return x - 0.5 * w;
}

// box_offset_exact's Newton steps are a chain of dependent floating-point work: 140 ns a
// call in a stand-alone loop over 10^6 random normals and fractions (once, 2026-12-23),
// which put stage 1 of the 512x512x200 head at 519 ms against 425-429 before it
// (BM_SurfaceDetermination/1/0/2, alternating runs). box_offset reads the same function
// from a table, 60 ns in that loop and within 2.2e-3 of the width w of the exact offset over
// 200,000 of its calls; stage 1 then measured 414-508 ms against 457-467 without the offset
// model at all, the machine's noise. By symmetry (the offset of 1 - f is minus that of f) the
// table holds f >= 1/2 only, over r1 = a1 / a0 and r2 = a2 / a1 (a0 >= a1 >= a2) and
// u = cbrt(2 (1 - f)), in which the cube-root tail at f -> 1 (where the box's last corner
// leaves the plane) is linear: offset / w = G(r1, r2, u) on a 33^3 grid, read trilinearly.
class OffsetTable {
 public:
  static constexpr int kN = 33;
  OffsetTable() : g_(static_cast<std::size_t>(kN * kN * kN)) {
    for (int k = 0; k < kN; ++k) {
      for (int j = 0; j < kN; ++j) {
        for (int i = 0; i < kN; ++i) {
          const double r1 = static_cast<double>(i) / (kN - 1);
          const double r2 = static_cast<double>(j) / (kN - 1);
          const double u = static_cast<double>(k) / (kN - 1);
          const double a[3] = {1.0, r1, r1 * r2};
          const double f = 1.0 - 0.5 * u * u * u;
          g_[(static_cast<std::size_t>(k) * kN + static_cast<std::size_t>(j)) * kN +
             static_cast<std::size_t>(i)] =
              static_cast<float>(box_offset_exact(f, a) / (a[0] + a[1] + a[2]));
        }
      }
    }
  }
  // offset / w for extents a0 >= a1 >= a2 (r1 = a1 / a0, r2 = a2 / a1) and 1/2 <= f < 1.
  double at(double r1, double r2, double u) const {
    const double x = r1 * (kN - 1), y = r2 * (kN - 1), z = u * (kN - 1);
    const int i = std::min(static_cast<int>(x), kN - 2);
    const int j = std::min(static_cast<int>(y), kN - 2);
    const int k = std::min(static_cast<int>(z), kN - 2);
    const double fx = x - i, fy = y - j, fz = z - k;
    const float* g = g_.data() + (static_cast<std::ptrdiff_t>(k) * kN + j) * kN + i;
    constexpr std::ptrdiff_t kSlab = static_cast<std::ptrdiff_t>(kN) * kN;
    const auto lerp = [](double p, double q, double t) { return p + (q - p) * t; };
    const double c00 = lerp(g[0], g[1], fx), c10 = lerp(g[kN], g[kN + 1], fx);
    const double c01 = lerp(g[kSlab], g[kSlab + 1], fx);
    const double c11 = lerp(g[kSlab + kN], g[kSlab + kN + 1], fx);
    return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
  }

 private:
  std::vector<float> g_;
};

}  // namespace

double box_offset(double f, const double a_in[3]) {
  static const OffsetTable table;  // built once, on first use (thread-safe)
  const BoxExtents box = sorted_extents(a_in);
  const double* a = box.a;
  const double w = box.w;
  if (double at_faces = 0.0; offset_at_faces(f, w, at_faces)) return at_faces;
  const double upper = f >= 0.5 ? f : 1.0 - f;
  const double r1 = a[1] / a[0], r2 = a[1] > 0.0 ? a[2] / a[1] : 0.0;
  const double g = table.at(r1, r2, std::cbrt(2.0 * (1.0 - upper)));
  return (f >= 0.5 ? g : -g) * w;
}

}  // namespace bsr::detail
