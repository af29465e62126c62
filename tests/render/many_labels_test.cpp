// More than 255 substances (VTK's label-map mask mode takes 8-bit labels only): 400 labels in
// 4x4-voxel tiles, every one drawn by each VTK view as BSR draws it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "bsr/renderer.hpp"
#include "bsr_vtk/vtk_view.hpp"

namespace bsr::test {
namespace {

// The viewer issue's bound on frontmost-substance agreement.
constexpr double kMinAgreement = 0.97;

// side x side labels in 4x4-voxel tiles on a slab 10 voxels deep, seen face on at 2 px per
// voxel; each method's view is held to kMinAgreement inside the tiles, and labels above 255
// must show as themselves.
void expect_tiles_drawn_where_bsr_draws_them(int side,
                                             std::initializer_list<vtk::VtkMethod> methods) {
  const int n = 4 * side;
  auto v = std::make_shared<Volume>();
  v->dims[0] = n;
  v->dims[1] = 10;
  v->dims[2] = n;
  v->labels.resize(static_cast<std::size_t>(v->voxel_count()));
  for (std::int64_t k = 0; k < n; ++k) {
    for (std::int64_t j = 0; j < 10; ++j) {
      for (std::int64_t i = 0; i < n; ++i) {
        v->labels[static_cast<std::size_t>(i + n * (j + 10 * k))] =
            static_cast<std::uint16_t>(1 + i / 4 + side * (k / 4));
      }
    }
  }
  std::vector<Substance> subs(static_cast<std::size_t>(side * side));
  for (std::size_t s = 0; s < subs.size(); ++s) {
    subs[s].name = "tile " + std::to_string(s + 1);
    subs[s].label = static_cast<std::uint16_t>(s + 1);
  }
  // 2 px per voxel (8 px per tile), and a margin around the face.
  const int px = 2 * n + 40;
  const View view = View::anterior(px, px, 0.5);
  Renderer bsr(v, subs);
  bsr.set_view(view);
  const Frame& a = bsr.render();
  for (auto method : methods) {
    vtk::VtkViewOptions o;
    o.method = method;
    o.identity_colours = true;
    vtk::VtkView vtk_view(v, subs, o);
    vtk_view.set_view(view);
    const Frame b = vtk_view.render_offscreen();
    // Labels, not edges, are under test here: count the pixels inside a tile, two pixels or
    // more from its edge (BSR's substance the same over the 5x5 neighbourhood), where the
    // views' half-pixel differences at boundaries cannot reach.
    std::size_t silhouette = 0, same = 0, above_255 = 0;
    for (int y = 2; y < a.height - 2; ++y) {
      for (int x = 2; x < a.width - 2; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * a.width + x;
        const std::int32_t s = a.substance[i];
        if (s < 0) continue;
        bool interior = true;
        for (int dy = -2; dy <= 2 && interior; ++dy) {
          for (int dx = -2; dx <= 2 && interior; ++dx) {
            interior = a.substance[i + static_cast<std::size_t>(dy * a.width + dx)] == s;
          }
        }
        if (!interior) continue;
        ++silhouette;
        // Identity colours tell 4,095 substances apart (16 levels a channel, vtk_view.cpp):
        // beyond, substance s shows as the one whose code its code wraps to, and tiles 4,096
        // apart are never neighbours.
        const std::int32_t code = (s + 1) % 4096;
        const std::int32_t shown = code == 0 ? Frame::kNoSubstance : code - 1;
        if (b.substance[i] == shown) {
          ++same;
          above_255 += subs[static_cast<std::size_t>(s)].label > 255 ? 1 : 0;
        }
      }
    }
    const double fraction = static_cast<double>(same) / static_cast<double>(silhouette);
    std::printf(
        "%d substances, %s: %.2f %% of %zu tile-interior pixels agree; %zu of them on "
        "labels above 255\n",
        side * side, vtk::to_string(method), 100.0 * fraction, silhouette, above_255);
    EXPECT_GE(fraction, kMinAgreement) << vtk::to_string(method);
    // Labels above 255 are most of the face: they must show as themselves.
    EXPECT_GT(above_255, silhouette / 3) << vtk::to_string(method);
  }
}

TEST(ManyLabels, FourHundredSubstancesEachDrawnWhereBsrDrawsIt) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "needs an X display (xvfb-run)";
  expect_tiles_drawn_where_bsr_draws_them(
      20, {vtk::VtkMethod::RaycastCpu, vtk::VtkMethod::RaycastGpu, vtk::VtkMethod::Surface});
}

// Over 4,096 substances the ray casts' transfer functions are built from tables, sorted once
// (raycast_view.cpp): point by point, 64,000 substances took over a minute to set up.
TEST(ManyLabels, SixThousandFourHundredSubstancesInTheRayCastsTables) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "needs an X display (xvfb-run)";
  expect_tiles_drawn_where_bsr_draws_them(80,
                                          {vtk::VtkMethod::RaycastCpu, vtk::VtkMethod::RaycastGpu});
}

}  // namespace
}  // namespace bsr::test
