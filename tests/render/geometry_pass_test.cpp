// Every method's geometry, read back as BSR's frames carry it (VtkView::render_geometry), so
// that the bench measures depth and normals for the VTK views too. Against the phantom's
// analytic truth, over pixels well inside the truth's silhouette where the view's frontmost
// substance is the truth's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bsr/renderer.hpp"
#include "bsr_phantom/phantom.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "render/head_scene.hpp"

namespace bsr::test {
namespace {

// The bounds, from the figures measured on 2026-12-21 on this phantom at 1.6 mm: depth, mean
// |error| in voxels, surfaces 0.21 (0.15 smoothed 20 iterations) and the GPU ray cast 0.60;
// the surfaces' normals 9.65 degrees unsmoothed (flying edges' staircase) and 3.05 smoothed.
// A readback in the wrong frame or convention misses by tens of mm or tens of degrees.
constexpr double kMaxDepthMeanVoxels = 1.0;
constexpr double kMaxNormalMeanDeg = 12.0;

struct Measured {
  double depth_mean_voxels = 0.0, normal_mean_deg = 0.0;
  std::size_t pixels = 0;
};

Measured measure(const Frame& geo, const Frame& ids, const phantom::Truth& t, double voxel_mm,
                 bool normals) {
  // Four pixels inside the silhouette on every side (the rims are where methods differ by
  // design).
  Measured m;
  double depth = 0.0, angle = 0.0;
  for (int y = 4; y < t.height - 4; ++y) {
    for (int x = 4; x < t.width - 4; ++x) {
      bool inside = true;
      for (int dy = -4; dy <= 4 && inside; ++dy) {
        for (int dx = -4; dx <= 4 && inside; ++dx) {
          inside = t.substance[static_cast<std::size_t>(y + dy) * t.width + x + dx] ==
                   t.substance[static_cast<std::size_t>(y) * t.width + x];
        }
      }
      const std::size_t p = static_cast<std::size_t>(y) * t.width + x;
      if (!inside || t.substance[p] < 0 || ids.substance[p] != t.substance[p]) continue;
      if (!std::isfinite(geo.depth_mm[p])) continue;
      depth += std::abs(static_cast<double>(geo.depth_mm[p] - t.depth_mm[p])) / voxel_mm;
      if (normals) {
        const double c = std::clamp(static_cast<double>(glm::dot(glm::normalize(geo.normal[p]),
                                                                 glm::normalize(t.normal[p]))),
                                    -1.0, 1.0);
        angle += std::acos(c) * 180.0 / 3.14159265358979323846;
      }
      ++m.pixels;
    }
  }
  if (m.pixels) {
    m.depth_mean_voxels = depth / static_cast<double>(m.pixels);
    m.normal_mean_deg = angle / static_cast<double>(m.pixels);
  }
  return m;
}

TEST(GeometryPass, TheVtkViewsDepthAndNormalsMatchTheTruth) {
  const double voxel = kRenderHeadVoxelMm;
  const phantom::Scene& s = render_head();
  const int size = 200;
  const View v =
      View::anterior(size, size, 2.0 * s.volume->bounding_radius_mm() / size).orbited(30, 20);
  const phantom::Truth t = s.phantom.trace(*s.volume, s.substances, v, Light{}, std::nullopt);
  double smoothed_deg = -1.0, unsmoothed_deg = -1.0;
  for (const auto& [method, smoothing] :
       {std::pair{vtk::VtkMethod::Surface, 0}, std::pair{vtk::VtkMethod::Surface, 20},
        std::pair{vtk::VtkMethod::RaycastGpu, 0}, std::pair{vtk::VtkMethod::RaycastCpu, 0}}) {
    vtk::VtkViewOptions o;
    o.method = method;
    o.smoothing_iterations = smoothing;
    vtk::VtkView view(s.volume, s.substances, o);
    view.set_view(v);
    const Frame shaded_before = view.render_offscreen();
    const Frame geo = view.render_geometry();
    // The pass leaves the view as it was.
    const Frame shaded_after = view.render_offscreen();
    EXPECT_TRUE(shaded_before.rgba == shaded_after.rgba) << vtk::to_string(method);
    vtk::VtkViewOptions io = o;
    io.identity_colours = true;
    vtk::VtkView ids_view(s.volume, s.substances, io);
    ids_view.set_view(v);
    const Frame ids = ids_view.render_offscreen();
    ASSERT_EQ(geo.depth_mm.size(), geo.pixel_count());
    if (!view.has_geometry_depth()) {
      // The CPU ray cast's image carries no depth: none is made up.
      EXPECT_TRUE(std::none_of(geo.depth_mm.begin(), geo.depth_mm.end(),
                               [](float z) { return std::isfinite(z); }));
      continue;
    }
    const Measured m = measure(geo, ids, t, voxel, view.has_geometry_normals());
    std::printf(
        "%s (smoothing %d): depth %.2f voxels, normal %.2f degrees (mean over %zu "
        "interior pixels)\n",
        vtk::to_string(method), smoothing, m.depth_mean_voxels, m.normal_mean_deg, m.pixels);
    if (view.has_geometry_normals())
      (smoothing ? smoothed_deg : unsmoothed_deg) = m.normal_mean_deg;
    EXPECT_GT(m.pixels, 5000u);
    EXPECT_LE(m.depth_mean_voxels, kMaxDepthMeanVoxels) << vtk::to_string(method);
    if (view.has_geometry_normals()) {
      EXPECT_LE(m.normal_mean_deg, kMaxNormalMeanDeg);
    }
  }
  // Windowed-sinc smoothing takes the staircase out of the surfaces' normals: a readback that
  // measured anything but the normals the shader lights with would not see it.
  EXPECT_LT(smoothed_deg, 0.75 * unsmoothed_deg);
}

}  // namespace
}  // namespace bsr::test
