// More than 255 substances (VTK's label-map mask mode takes 8-bit labels only): 400 labels in
// 4x4-voxel tiles, every one drawn by each VTK view as BSR draws it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>

#include "bsr/renderer.hpp"
#include "bsr_vtk/vtk_view.hpp"

namespace bsr::test {
namespace {

// The viewer issue's bound on frontmost-substance agreement.
constexpr double kMinAgreement = 0.97;

TEST(ManyLabels, FourHundredSubstancesEachDrawnWhereBsrDrawsIt) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "needs an X display (xvfb-run)";
  auto v = std::make_shared<Volume>();
  v->dims[0] = 80;
  v->dims[1] = 10;
  v->dims[2] = 80;
  v->labels.resize(static_cast<std::size_t>(v->voxel_count()));
  for (std::int64_t k = 0; k < 80; ++k) {
    for (std::int64_t j = 0; j < 10; ++j) {
      for (std::int64_t i = 0; i < 80; ++i) {
        v->labels[static_cast<std::size_t>(i + 80 * (j + 10 * k))] =
            static_cast<std::uint16_t>(1 + i / 4 + 20 * (k / 4));
      }
    }
  }
  std::vector<Substance> subs(400);
  for (std::size_t s = 0; s < subs.size(); ++s) {
    subs[s].name = "tile " + std::to_string(s + 1);
    subs[s].label = static_cast<std::uint16_t>(s + 1);
  }
  // 2 px per voxel (8 px per tile), and a margin around the 80 mm face.
  const View view = View::anterior(200, 200, 0.5);
  Renderer bsr(v, subs);
  bsr.set_view(view);
  const Frame& a = bsr.render();
  for (auto method :
       {vtk::VtkMethod::RaycastCpu, vtk::VtkMethod::RaycastGpu, vtk::VtkMethod::Surface}) {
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
        if (b.substance[i] == s) {
          ++same;
          above_255 += subs[static_cast<std::size_t>(s)].label > 255 ? 1 : 0;
        }
      }
    }
    const double fraction = static_cast<double>(same) / static_cast<double>(silhouette);
    std::printf("%s: %.2f %% of %zu tile-interior pixels agree; %zu of them on labels above 255\n",
                vtk::to_string(method), 100.0 * fraction, silhouette, above_255);
    EXPECT_GE(fraction, kMinAgreement) << vtk::to_string(method);
    // Labels 256-400 are more than a third of the face: they must show as themselves.
    EXPECT_GT(above_255, silhouette / 3) << vtk::to_string(method);
  }
}

}  // namespace
}  // namespace bsr::test
