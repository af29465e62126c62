// The three views on one camera: BSR, VTK's ray casts and VTK's surfaces must agree on which
// substance is frontmost at 97 % or more of the silhouette pixels (the viewer issue's bound),
// with and without the clip plane. VTK renders each substance in an identity colour (flat,
// unlit, opaque) so its frontmost substance can be read back from the pixels.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

#include "bsr/phantom.hpp"
#include "bsr/renderer.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/vtk_view.hpp"

namespace bsr::test {
namespace {

// The viewer issue's bound on frontmost-substance agreement.
constexpr double kMinAgreement = 0.97;

const phantom::Scene& scene() {
  static const phantom::Scene s = [] {
    const std::int64_t dims[3] = {110, 130, 120};
    return phantom::make_head_scene(dims, glm::dvec3(1.6, 1.6, 1.6));
  }();
  return s;
}

struct Agreement {
  double fraction = 0.0;
  std::size_t silhouette = 0;
};

// Pixels where either frame shows a substance; the share of them where both show the same.
Agreement agree(const Frame& a, const Frame& b) {
  Agreement r;
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i) {
    if (a.substance[i] == Frame::kNoSubstance && b.substance[i] == Frame::kNoSubstance) continue;
    ++r.silhouette;
    same += a.substance[i] == b.substance[i] ? 1 : 0;
  }
  r.fraction = r.silhouette ? static_cast<double>(same) / static_cast<double>(r.silhouette) : 0.0;
  return r;
}

// Writes the two frames' substance maps for a person to look at when the bound fails.
void save_on_failure(const Frame& bsr, const Frame& other, const std::string& name) {
  auto paint = [](const Frame& f) {
    Frame out = f;
    for (std::size_t i = 0; i < f.pixel_count(); ++i) {
      double c[3] = {0, 0, 0};
      if (f.substance[i] >= 0)
        vtk::VtkView::identity_colour(static_cast<std::size_t>(f.substance[i]), c);
      for (int k = 0; k < 3; ++k) out.rgba[4 * i + k] = static_cast<std::uint8_t>(255.0 * c[k]);
    }
    return out;
  };
  vtk::write_png(paint(bsr), name + "_bsr.png");
  vtk::write_png(paint(other), name + "_vtk.png");
  std::printf("saved %s_bsr.png and %s_vtk.png\n", name.c_str(), name.c_str());
}

struct Case {
  double azimuth, elevation;
  bool clipped;
};

class Agreement3 : public ::testing::TestWithParam<vtk::VtkMethod> {};

TEST_P(Agreement3, FrontmostSubstanceMatchesBsr) {
  const auto& s = scene();
  const int size = 200;
  const double pixel_mm = 2.0 * s.volume->bounding_radius_mm() / size;
  Renderer bsr(s.volume, s.substances);
  vtk::VtkViewOptions o;
  o.method = GetParam();
  o.identity_colours = true;
  vtk::VtkView view(s.volume, s.substances, o);
  const glm::dvec3 c = s.volume->center_world();
  // A coronal plane widget through the centre, larger than the head. The grid's centre lies
  // on a voxel face (130 voxels in y), where the nearest voxel is a tie that rounding error
  // settles either way; the plane sits a quarter voxel behind it.
  const double y = 0.25 * s.volume->spacing.y;
  const ClipPolygon clip = ClipPolygon::from_plane_widget(
      c + glm::dvec3(-150, y, -150), c + glm::dvec3(150, y, -150), c + glm::dvec3(-150, y, 150));
  const Case cases[] = {{0, 0, false},  {40, 20, false}, {-70, 10, false}, {150, -30, false},
                        {20, 10, true}, {-35, 25, true}, {0, 0, true}};
  for (const Case& k : cases) {
    const View v = View::anterior(size, size, pixel_mm).orbited(k.azimuth, k.elevation);
    bsr.set_view(v);
    view.set_view(v);
    bsr.set_clip(k.clipped ? std::optional<ClipPolygon>(clip) : std::nullopt);
    view.set_clip(k.clipped ? std::optional<ClipPolygon>(clip) : std::nullopt);
    const Frame& a = bsr.render();
    const Frame b = view.render_offscreen();
    const Agreement r = agree(a, b);
    std::printf("%s view %g,%g%s: %.2f %% of %zu silhouette pixels agree\n",
                vtk::to_string(GetParam()), k.azimuth, k.elevation, k.clipped ? " clipped" : "",
                100.0 * r.fraction, r.silhouette);
    EXPECT_GT(r.silhouette, static_cast<std::size_t>(size * size / 10));  // a head, not a speck
    EXPECT_GE(r.fraction, kMinAgreement)
        << vtk::to_string(GetParam()) << " at " << k.azimuth << "," << k.elevation;
    if (r.fraction < kMinAgreement) {
      save_on_failure(a, b,
                      std::string("agreement_") + vtk::to_string(GetParam()) + "_" +
                          std::to_string(static_cast<int>(k.azimuth)) + "_" +
                          std::to_string(static_cast<int>(k.elevation)));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, Agreement3,
                         ::testing::Values(vtk::VtkMethod::RaycastCpu, vtk::VtkMethod::RaycastGpu,
                                           vtk::VtkMethod::Surface),
                         [](const auto& param_info) {
                           std::string n = vtk::to_string(param_info.param);
                           for (char& ch : n) ch = ch == '-' ? '_' : ch;
                           return n;
                         });

}  // namespace
}  // namespace bsr::test
