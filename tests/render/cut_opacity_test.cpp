// One rule for the cut in every view: it is as transparent as its substance. With every
// substance at opacity 0.3, a pixel of the cut is 0.3 of the cut's grey over what lies behind
// the plane, in BSR (compositing_stage.cpp, paint_cut) and in each VTK view's cap
// (clip_cap.cpp, drawn over the view in a layer of its own). An opaque cap would leave the
// pixel as it is at opacity 1.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "bsr/renderer.hpp"
#include "bsr_phantom/phantom.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "render/head_scene.hpp"

namespace bsr::test {
namespace {

constexpr float kOpacity = 0.3f;
// A pixel's grey at opacity a is at least a times its grey at opacity 1 (the cut's own grey,
// opaque there), less two levels of 8-bit rounding in either frame.
constexpr double kRoundingLevels = 2.0;
// The cut must change visibly: a mean change of at least 10 of 255 levels over the cut's
// pixels (measured on 2026-12-21: BSR 75.9, surfaces 49.1, CPU ray cast 112.8, GPU ray cast
// 92.2; with an opaque cap each VTK view changes by 0.0).
constexpr double kMinMeanChange = 10.0;

const phantom::Scene& scene() { return render_head(); }

double grey(const Frame& f, std::size_t p) {
  return (f.rgba[4 * p] + f.rgba[4 * p + 1] + f.rgba[4 * p + 2]) / 3.0;
}

// Where BSR's frontmost layer lies on the plane (within a voxel): the cut's pixels.
std::vector<std::size_t> cut_pixels(const Frame& bsr, const View& v, const ClipPolygon& clip,
                                    const Volume& volume) {
  glm::dvec3 n = glm::normalize(
      glm::cross(clip.vertices[1] - clip.vertices[0], clip.vertices[3] - clip.vertices[0]));
  std::vector<std::size_t> out;
  for (std::size_t p = 0; p < bsr.pixel_count(); ++p) {
    if (bsr.voxel[p] < 0) continue;
    const auto i = static_cast<std::size_t>(bsr.voxel[p]);
    const glm::dvec3 ijk(static_cast<double>(i % volume.dims[0]),
                         static_cast<double>((i / volume.dims[0]) % volume.dims[1]),
                         static_cast<double>(i / (volume.dims[0] * volume.dims[1])));
    const double d = std::abs(glm::dot(volume.index_to_world(ijk) - clip.vertices[0], n));
    // Away from the cut's rim, where the two renderers' edges may differ by a pixel.
    const int x = static_cast<int>(p % bsr.width), y = static_cast<int>(p / bsr.width);
    if (d < 0.5 * volume.spacing.y && x > 2 && y > 2 && x < v.width - 3 && y < v.height - 3) {
      bool interior = true;
      for (const std::size_t q : {p - 3, p + 3, p - 3 * bsr.width, p + 3 * bsr.width}) {
        interior = interior && bsr.substance[q] == bsr.substance[p];
      }
      if (interior) out.push_back(p);
    }
  }
  return out;
}

struct Change {
  double mean = 0.0;      // mean |grey at a - grey at 1|
  std::size_t below = 0;  // pixels darker than a times their opaque grey
};

Change change(const Frame& opaque, const Frame& translucent, const std::vector<std::size_t>& px) {
  Change c;
  for (const std::size_t p : px) {
    const double g1 = grey(opaque, p), ga = grey(translucent, p);
    c.mean += std::abs(ga - g1);
    c.below += ga < kOpacity * g1 - kRoundingLevels ? 1 : 0;
  }
  if (!px.empty()) c.mean /= static_cast<double>(px.size());
  return c;
}

TEST(CutOpacity, TheCutIsAsTransparentAsItsSubstanceInEveryView) {
  const auto& s = scene();
  const int size = 200;
  const View v =
      View::anterior(size, size, 2.0 * s.volume->bounding_radius_mm() / size).orbited(20, 15);
  const glm::dvec3 c = s.volume->center_world();
  const double y = 0.25 * s.volume->spacing.y;
  ClipPolygon clip = ClipPolygon::from_plane_widget(
      c + glm::dvec3(-150, y, -150), c + glm::dvec3(150, y, -150), c + glm::dvec3(-150, y, 150));
  clip.extent = ClipExtent::WholePlane;
  std::vector<Substance> faint = s.substances;
  for (auto& sub : faint) sub.opacity = kOpacity;

  Renderer bsr(s.volume, s.substances);
  bsr.set_view(v);
  bsr.set_clip(clip);
  const Frame bsr_opaque = bsr.render();
  const std::vector<std::size_t> px = cut_pixels(bsr_opaque, v, clip, *s.volume);
  ASSERT_GT(px.size(), 2000u);  // the head's section, not a sliver
  for (std::size_t i = 0; i < faint.size(); ++i) bsr.set_substance(i, faint[i]);
  const Change b = change(bsr_opaque, bsr.render(), px);
  std::printf("BSR: the cut's %zu pixels change by %.1f levels at opacity %.1f, %zu below\n",
              px.size(), b.mean, static_cast<double>(kOpacity), b.below);
  EXPECT_GE(b.mean, kMinMeanChange);
  EXPECT_EQ(b.below, 0u);

  for (const vtk::VtkMethod m :
       {vtk::VtkMethod::Surface, vtk::VtkMethod::RaycastCpu, vtk::VtkMethod::RaycastGpu}) {
    vtk::VtkViewOptions o;
    o.method = m;
    vtk::VtkView view(s.volume, s.substances, o);
    view.set_view(v);
    view.set_clip(clip);
    const Frame opaque = view.render_offscreen();
    for (std::size_t i = 0; i < faint.size(); ++i) view.set_substance(i, faint[i]);
    const Change k = change(opaque, view.render_offscreen(), px);
    std::printf("%s: the cut's pixels change by %.1f levels, %zu below\n", vtk::to_string(m),
                k.mean, k.below);
    EXPECT_GE(k.mean, kMinMeanChange) << vtk::to_string(m);
    EXPECT_EQ(k.below, 0u) << vtk::to_string(m);
  }
}

}  // namespace
}  // namespace bsr::test
