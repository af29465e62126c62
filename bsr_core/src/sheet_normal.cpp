// Stage 1's sheet normal of a one-voxel layer (internal/sheet_normal.hpp), which
// normal_of_voxel in surface_stage.cpp takes as the shading normal.
#include "internal/sheet_normal.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace bsr::detail {

namespace {

// A one-voxel layer takes its sheet's normal (layer_normal) only across slices at least this
// many times thicker than the finest spacing, where a wall thinner than a slice lies in one
// slice over a wide patch (the 4 mm shell at 1/1/5). On the frog (1/1/1.5, 15 label-only
// tissues) its thin tissues' one-voxel steps took it too, at 8 % more stage 1, and moved its
// picture away from VTK's (the luminance RMSE of ImageBaselines.FrogEveryMethod's BSR frame
// against the ray cast's 40.5 -> 41.4 levels, against the surfaces' 44.6 -> 46.2; SSIM against
// its own baseline 0.978, 2026-12-25).
constexpr double kLayerAxisRatio = 2.0;

// The least and middle eigenvalues of the symmetric 3x3 matrix `a`, and a unit eigenvector of
// the least; false where all three are equal. The eigenvalues in closed form (O. K. Smith,
// "Eigenvalues of a symmetric 3x3 matrix", Commun. ACM 4(4), 1961): with q = tr(a) / 3 and
// p^2 = |a - q I|_F^2 / 6, B = (a - q I) / p has eigenvalues 2 cos(phi + 2 pi k / 3),
// phi = acos(det(B) / 2) / 3. The eigenvector is the largest of the cross products of two
// rows of a - lambda I, which span its orthogonal complement; it is well conditioned where the
// least eigenvalue stands clear of the middle one, as layer_normal requires. In place of
// cyclic Jacobi rotations (eight sweeps), which took 8.8 % of the frog's stage 1 in perf
// against 3.6 % for gathering the ball (2026-12-25).
bool least_eigenvector(const double a[3][3], glm::dvec3& vec, double& least, double& middle) {
  const double p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
  const double q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
  const double d0 = a[0][0] - q, d1 = a[1][1] - q, d2 = a[2][2] - q;
  const double p = std::sqrt((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1) / 6.0);
  if (!(p > 0.0)) return false;
  const double b00 = d0 / p, b11 = d1 / p, b22 = d2 / p;
  const double b01 = a[0][1] / p, b02 = a[0][2] / p, b12 = a[1][2] / p;
  const double det =
      b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02);
  const double phi = std::acos(std::clamp(0.5 * det, -1.0, 1.0)) / 3.0;
  constexpr double kThirdTurn = 2.0943951023931954923;  // 2 pi / 3
  const double largest = q + 2.0 * p * std::cos(phi);
  least = q + 2.0 * p * std::cos(phi + kThirdTurn);
  middle = 3.0 * q - largest - least;
  const glm::dvec3 r0(a[0][0] - least, a[0][1], a[0][2]);
  const glm::dvec3 r1(a[0][1], a[1][1] - least, a[1][2]);
  const glm::dvec3 r2(a[0][2], a[1][2], a[2][2] - least);
  const glm::dvec3 c[3] = {glm::cross(r0, r1), glm::cross(r0, r2), glm::cross(r1, r2)};
  int best = 0;
  for (int t = 1; t < 3; ++t) {
    if (glm::dot(c[t], c[t]) > glm::dot(c[best], c[best])) best = t;
  }
  const double len = glm::length(c[best]);
  if (!(len > 0.0)) return false;
  vec = c[best] / len;
  return true;
}

}  // namespace

LayerBall LayerBall::for_grid(const Volume& volume) {
  LayerBall ball;
  const glm::dvec3& h = volume.spacing;
  const double coarsest = std::max({h.x, h.y, h.z});
  // Radius 1.5 coarsest spacings (layer_normal), at most kMaxReach voxels along an axis.
  constexpr int kMaxReach = 8;
  const double radius = 1.5 * coarsest;
  for (int a = 0; a < 3; ++a) {
    // The minimum in double: radius / h of a 1e-10 mm axis does not fit an int.
    ball.reach[a] = static_cast<int>(std::min<double>(kMaxReach, std::floor(radius / h[a] + 1e-9)));
  }
  for (int a = 0; a < 3; ++a) {
    ball.axis[a] = h[a] >= kLayerAxisRatio * std::min({h.x, h.y, h.z});
  }
  // No layer axis (isotropic and near-isotropic grids): one_voxel_layer never holds, so the
  // ball is never built: it would be read by no voxel, and each request (each label) binds one.
  if (!ball.axis[0] && !ball.axis[1] && !ball.axis[2]) return ball;
  const int* r = ball.reach;
  for (int dz = -r[2]; dz <= r[2]; ++dz) {
    for (int dy = -r[1]; dy <= r[1]; ++dy) {
      for (int dx = -r[0]; dx <= r[0]; ++dx) {
        const glm::dvec3 q = h * glm::dvec3(dx, dy, dz);
        if (glm::dot(q, q) > radius * radius) continue;
        ball.moments.push_back(
            {1, dx, dy, dz, dx * dx, dx * dy, dx * dz, dy * dy, dy * dz, dz * dz});
        ball.offsets.push_back({dx, dy, dz});
        ball.linear.push_back(dx + volume.dims[0] * (dy + volume.dims[1] * dz));
      }
    }
  }
  return ball;
}

// Whether surface voxel (i, j, k) of `label` is a layer one voxel thick along some axis of
// LayerBall::axis, with one material on both sides of it there: a 4 mm wall
// in 5 mm slices near a shell's pole, or a one-slice septum. Such a voxel holds both of the
// layer's faces, so that its gradients, of the intensity or of the mask, cancel across the
// layer and what is left lies in the layer's plane, whatever the layer's tilt. Two different
// materials either side (the phantom's 3 mm skin at the crown, air above and skull below) are
// not such a layer: the gradient of "not the faced material" and the third-material fit
// follow it (Normals.ThickSlicesFollowALayerThinnerThanASlice).
bool one_voxel_layer(const Volume& volume, const LayerBall& ball, std::uint16_t label,
                     std::int64_t i, std::int64_t j, std::int64_t k) {
  const std::uint16_t* labels = volume.labels.data();
  const std::int64_t stride[3] = {1, volume.dims[0], volume.dims[0] * volume.dims[1]};
  const std::int64_t at[3] = {i, j, k};
  const std::int64_t idx = i + stride[1] * j + stride[2] * k;
  for (int a = 0; a < 3; ++a) {
    if (!ball.axis[a] || at[a] == 0 || at[a] + 1 >= volume.dims[a]) continue;
    const std::uint16_t below = labels[idx - stride[a]];
    if (below != label && labels[idx + stride[a]] == below) return true;
  }
  return false;
}

// The normal of a one-voxel layer (one_voxel_layer) from the layer's shape rather than from a
// gradient across it: the direction of least spread of the substance's voxel centres within
// a ball about the voxel (the least eigenvector of their positions' covariance, in mm), the
// normal of the sheet they form. Of its two senses it takes the one toward the side of the
// sheet's middle the voxel's centre lies on (the centre against the ball's centroid), so that
// the voxel shows the face it is nearer: the outer one where the layer's voxels step outward,
// the inner one where they step in. The ball must reach the next slices' voxels of the sheet
// to see its tilt: radius 1.5 coarsest spacings (7.5 mm at 1/1/5: the slices either side and
// 7 voxels in plane), and at most 8 voxels along an axis (at most 17 x 17 x 3 voxels;
// LayerBall::moments). On the thin shell (40/36 mm) at 1/1/5,
// Silhouettes.FollowTheSubVoxelSurface, 2026-12-25: 0.163 -> -0.074 mm label-only and 0.284
// -> 0.048 with intensity (the ball 1 coarsest spacing: 0.311 and 0.408, as it reaches only
// the voxels straight above and below; 2 spacings: -0.097 and 0.028); the analytic normals in
// these voxels alone gave -0.065 and 0.057. False where the ball holds too few voxels or they
// do not form a sheet.
bool layer_normal(const Volume& volume, const LayerBall& ball, std::uint16_t label, std::int64_t i,
                  std::int64_t j, std::int64_t k, glm::dvec3& out) {
  const std::uint16_t* labels = volume.labels.data();
  const std::int64_t* dims = volume.dims;
  const int* reach = ball.reach;
  const bool interior = i >= reach[0] && j >= reach[1] && k >= reach[2] && i + reach[0] < dims[0] &&
                        j + reach[1] < dims[1] && k + reach[2] < dims[2];
  const std::int64_t base = i + dims[0] * (j + dims[1] * k);
  // The moments of the substance's voxels in the ball, in index units: integers, exact in any
  // order.
  std::int64_t m[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const std::size_t taps = ball.linear.size();
  for (std::size_t t = 0; t < taps; ++t) {
    std::int32_t in = 0;
    if (interior) {
      in = labels[base + ball.linear[t]] == label ? 1 : 0;
    } else {
      const auto& o = ball.offsets[t];
      const std::int64_t x = i + o[0], y = j + o[1], z = k + o[2];
      if (x < 0 || y < 0 || z < 0 || x >= dims[0] || y >= dims[1] || z >= dims[2]) continue;
      in = labels[x + dims[0] * (y + dims[1] * z)] == label ? 1 : 0;
    }
    const auto& moments = ball.moments[t];
    for (int c = 0; c < 10; ++c) m[c] += static_cast<std::int64_t>(in * moments[c]);
  }
  const glm::dvec3& h = volume.spacing;
  const double n = static_cast<double>(m[0]);
  const double sum[3] = {h.x * static_cast<double>(m[1]), h.y * static_cast<double>(m[2]),
                         h.z * static_cast<double>(m[3])};
  const int pair[3][3] = {{4, 5, 6}, {5, 7, 8}, {6, 8, 9}};
  double sum2[3][3];
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) sum2[a][b] = h[a] * h[b] * static_cast<double>(m[pair[a][b]]);
  }
  // A plane needs three points off a line; four voxels at least.
  if (n < 4.0) return false;
  constexpr double kSheetSpread = 0.5;
  double cov[3][3];
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) cov[a][b] = sum2[a][b] / n - (sum[a] / n) * (sum[b] / n);
  }
  double least = 0.0, middle = 0.0;
  glm::dvec3 e;
  // A sheet spreads at least twice as far along its second direction as along its normal; a
  // line or a blob has no normal of its own.
  if (!least_eigenvector(cov, e, least, middle) || !(least < kSheetSpread * middle)) return false;
  // The centre's offset from the centroid along e: -e . mean(q).
  const double side = -(e.x * sum[0] + e.y * sum[1] + e.z * sum[2]);
  out = side >= 0.0 ? e : -e;
  return true;
}

}  // namespace bsr::detail
