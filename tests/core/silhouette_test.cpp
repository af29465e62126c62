// Silhouettes against analytic ones: a sphere (radius 40 mm), an ellipsoid (40/30/24 mm), a
// thin shell (40/36 mm) and a shell with a 7 mm wall (40/33 mm), box-sampled (each voxel the
// fraction of its box inside, from sub-samples about 0.25 mm apart on every axis, box_sampled in
// scene.hpp; labels by majority), label-only and with that fraction as intensity, at
// 0.5/0.5/0.5, 1/1/1, 1/1/2.5 and 1/1/5 mm, seen in 8 seeded views at 3.3 px/mm. The bias is the
// mean outward displacement of BSR's silhouette: the covered area's excess over the analytic
// projection's, divided by that projection's perimeter (for a circle, the radius bias).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "scene.hpp"

namespace bsr::test {
namespace {

constexpr double kPxPerMm = 3.3;
constexpr int kViews = 8;
constexpr int kSize = 320;  // 97 mm across, the 80 mm shapes with room
constexpr double kPi = 3.14159265358979323846;

struct Shape {
  const char* name;
  Ellipsoid body;  // tests/core/scene.hpp
};

// The analytic silhouette of the outer ellipsoid seen along `forward`: an ellipse. Its area
// is pi a b c |M^-1 d|, and its semi-axes come from the projected quadric; the perimeter by
// Ramanujan's second approximation.
std::pair<double, double> ellipse_area_perimeter(const glm::dvec3& r, const glm::dmat3& rot) {
  // View-space axes in world coordinates: the rotation's rows (View's convention does not
  // matter: the silhouette's shape depends only on the direction).
  const glm::dvec3 u = glm::transpose(rot)[0], v = glm::transpose(rot)[1],
                   d = glm::transpose(rot)[2];
  // The silhouette of x^T A x = 1, A = diag(1/r^2), projected along d: the 2x2 quadric
  // B = P^T (A - A d d^T A / (d^T A d)) P with P = [u v].
  const glm::dmat3 A(glm::dvec3(1.0 / (r.x * r.x), 0, 0), glm::dvec3(0, 1.0 / (r.y * r.y), 0),
                     glm::dvec3(0, 0, 1.0 / (r.z * r.z)));
  const glm::dvec3 Ad = A * d;
  const double dAd = glm::dot(d, Ad);
  const auto q = [&](const glm::dvec3& a, const glm::dvec3& b) {
    return glm::dot(a, A * b) - glm::dot(a, Ad) * glm::dot(b, Ad) / dAd;
  };
  const double b11 = q(u, u), b12 = q(u, v), b22 = q(v, v);
  const double tr = b11 + b22, det = b11 * b22 - b12 * b12;
  const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  const double l1 = 0.5 * tr + disc, l2 = 0.5 * tr - disc;  // eigenvalues: 1/semi-axis^2
  const double a = 1.0 / std::sqrt(l2), b = 1.0 / std::sqrt(l1);
  const double h = (a - b) * (a - b) / ((a + b) * (a + b));
  const double perimeter = kPi * (a + b) * (1.0 + 3.0 * h / (10.0 + std::sqrt(4.0 - 3.0 * h)));
  return {kPi * a * b, perimeter};
}

// The mean bias over the views, in mm.
double silhouette_bias_mm(const Shape& shape, const glm::dvec3& spacing, bool with_intensity) {
  const auto volume = box_sampled(shape.body, spacing, with_intensity, 12.0);
  Substance s;
  s.name = shape.name;
  s.label = 1;
  Renderer r(volume, {s});
  std::mt19937_64 rng(2026);
  double sum = 0.0;
  for (int k = 0; k < kViews; ++k) {
    View view = View::anterior(kSize, kSize, 1.0 / kPxPerMm);
    view.rotation = random_rotation(rng);
    r.set_view(view);
    const Frame& f = r.render();
    const auto covered = std::count_if(f.substance.begin(), f.substance.end(),
                                       [](std::int32_t sub) { return sub >= 0; });
    const double area_mm2 = static_cast<double>(covered) / (kPxPerMm * kPxPerMm);
    const auto [truth_area, perimeter] = ellipse_area_perimeter(shape.body.radii, view.rotation);
    sum += (area_mm2 - truth_area) / perimeter;
  }
  return sum / kViews;
}

// The bound is 0.1 voxel (of the finest spacing) at every spacing, for every case. Two cases met
// it last, on 2026-12-25. Label-only at 0.5/0.5/0.5: 0.113-0.115 voxel with the label-only
// offset's block 3x3x3 there, 0.053-0.064 since it reaches two finest spacings
// (surface_stage.cpp). And the thin shell at 1/1/5: its 4 mm wall is thinner than a slice, so that
// near its poles the wall lies in one slice, a layer one voxel thick between the hollow and the
// air, where every gradient across the layer cancels and the estimated normal lay in the slice's
// plane whatever the wall's tilt. Such a voxel now takes its sheet's normal, from the spread of the
// substance's voxels about it (layer_normal, sheet_normal.cpp): 0.163 -> -0.074 mm label-only,
// 0.284 -> 0.048 with intensity (2026-12-25; the analytic normals in those voxels alone gave -0.065
// and 0.057). Before it, with intensity, where the ramp fit's 4 mm reach in plane crosses the wall
// its samples of the outside material across the wall count as the substance's plateau
// (fitted_normal): 0.553 -> 0.334, and 0.284 with a one-voxel layer read label-only, which the
// sheet's normal replaced. The shell with a 7 mm wall, thicker than a slice, gave +0.009 mm
// label-only and +0.017 with intensity before these (0.083 and 0.062 with the flat plane
// below), +0.009 and +0.005 with them.
//
// On 5 mm slices a grazing ray crosses a box 5 mm deep, over which a convex surface curves
// away from the voxel's flat sub-voxel plane by its sagitta, kappa (2.5 mm)^2 / 2: 0.08 mm on
// the 40 mm sphere, 0.22 mm where the ellipsoid's radius of curvature is 14.4 mm. The rim test
// takes the sphere of the surface's curvature through the plane's foot instead
// (splat_stage.cpp; SurfacePlane::curvature, estimated from the neighbours' normals in
// surface_curvature.cpp) where its sagitta reaches a tenth of a pixel: at 1/1/5, the sphere
// 0.099 -> 0.055 mm label-only and 0.072 -> 0.036 with intensity, the ellipsoid 0.153 -> 0.063
// and 0.112 -> 0.014, the thin shell 0.214 -> 0.163 and 0.582 -> 0.553 (with the sphere in
// every grazing voxel, whatever its sagitta: 0.041, 0.012, 0.056, 0.005, 0.154 and 0.549).
// With every voxel's curvature set to the 40 mm sphere's 0.025 / mm instead, the sphere gave
// 0.000 and -0.013 mm, which located the fault.
//
// Until 2026-12-25 the boxes were sampled 4 x 4 x 4 whatever the spacing: 1.25 mm apart
// across a 5 mm slice, where a fraction quantised to 1/8 of the slab moves an axis-aligned
// boundary by up to 0.6 mm, so the data missed the 0.1 mm that is measured. With those
// volumes: 0.053-0.096 mm at 1/1/2.5 (the shell label-only -0.006) and 0.136-0.611 at 1/1/5.
//
// The sub-voxel offset inverts the box's own distribution along the normal (box_offset in
// box_offset.cpp) instead of the line (f - 1/2) w, the rim test drops a grazing pixel behind a
// closed face too where the neighbour there is projected itself, or where the voxel's plane,
// carried one box deeper, still keeps the ray outside (splat_stage.cpp), and the margin the
// plane allows is 0.1 px (it was 0.25: RendererOptions::surface_margin_px). That took these
// biases from 0.283-0.317 mm at 1/1/1, 0.486-0.677 at 1/1/2.5 and 0.941-1.175 at 1/1/5 to
// 0.055-0.070, -0.020-0.071 and 0.072-0.582 before the sphere (with the plane carried into
// every closed neighbour, 0.075-0.086, 0.036-0.134 and 0.188-0.671; with the 0.25 px margin as
// well, 0.116-0.125, 0.155-0.590 and 0.222-1.127), and label-only the mask's block is
// near-isotropic in mm on thick slices (surface_stage.cpp; 0.187-0.212 and 0.515-0.629
// label-only at 1/1/2.5 and 1/1/5 with 3x3x3). Tried first on 2026-12-23 and taken out then:
// per-voxel planes that follow the surface closely leave cracks between neighbours' planes,
// and it opened 8, 12, 667 and 6,616 holes over NoHolesTenThousand's views (footprint_test.cpp)
// at z/x 1, 2.5, 5 and 8. Since stage 3 refills the trimmed pixels that covered ones enclose,
// it opens 0, 0, 0 and 97, and 0, 0, 0 and 0 since the refill empties a trimmed chain only
// within the trim's reach of an uncovered pixel.

// The bound, in voxels of the finest spacing.
constexpr double kIssueBoundVoxel = 0.1;

TEST(Silhouettes, FollowTheSubVoxelSurface) {
  const Shape shapes[] = {{"sphere", {glm::dvec3(40.0)}},
                          {"ellipsoid", {glm::dvec3(40.0, 30.0, 24.0)}},
                          {"shell", {glm::dvec3(40.0), 36.0}},
                          {"shell 7mm", {glm::dvec3(40.0), 33.0}}};
  const glm::dvec3 spacings[] = {glm::dvec3(0.5), glm::dvec3(1.0), glm::dvec3(1.0, 1.0, 2.5),
                                 glm::dvec3(1.0, 1.0, 5.0)};
  for (const glm::dvec3& spacing : spacings) {
    for (const Shape& shape : shapes) {
      for (const bool with_intensity : {false, true}) {
        const double bias = silhouette_bias_mm(shape, spacing, with_intensity);
        std::printf(
            "%.1f/%.1f/%.1f %-9s %-10s: silhouette bias %+.3f mm = %+.2f px = %+.3f voxel\n",
            spacing.x, spacing.y, spacing.z, shape.name,
            with_intensity ? "intensity" : "label-only", bias, bias * kPxPerMm, bias / spacing.x);
        EXPECT_LT(std::abs(bias), kIssueBoundVoxel * spacing.x)
            << shape.name << " at " << spacing.x << "/" << spacing.y << "/" << spacing.z
            << (with_intensity ? " with intensity" : " label-only");
      }
    }
  }
}

}  // namespace
}  // namespace bsr::test
