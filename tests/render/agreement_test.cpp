// The three views on one camera: BSR, VTK's ray casts and VTK's surfaces must agree on which
// substance is frontmost at 97 % or more of the silhouette pixels (the viewer issue's bound),
// with and without the clip plane. VTK renders each substance in an identity colour (flat,
// unlit, opaque) so its frontmost substance can be read back from the pixels.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

#include "bsr/renderer.hpp"
#include "bsr_phantom/phantom.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "render/head_scene.hpp"
#include "render/vtk_methods.hpp"

namespace bsr::test {
namespace {

// The viewer issue's bound on frontmost-substance agreement.
constexpr double kMinAgreement = 0.97;

const phantom::Scene& scene() { return render_head(); }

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

// What cuts the head: nothing; a rectangle larger than the head (either extent cuts the same);
// a 40 mm square through the centre, far smaller than the head's section, cutting the whole
// plane or only inside its own projection (the paper's polygon).
enum class Cut { None, Large, SmallWholePlane, SmallPolygon };

struct Case {
  double azimuth, elevation;
  Cut cut;
};

const char* to_string(Cut c) {
  switch (c) {
    case Cut::None:
      return "";
    case Cut::Large:
      return " clipped";
    case Cut::SmallWholePlane:
      return " small polygon, whole plane";
    case Cut::SmallPolygon:
      return " small polygon, polygon only";
  }
  return "?";
}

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
  const ClipPolygon large = ClipPolygon::from_plane_widget(
      c + glm::dvec3(-150, y, -150), c + glm::dvec3(150, y, -150), c + glm::dvec3(-150, y, 150));
  const ClipPolygon small = ClipPolygon::from_plane_widget(
      c + glm::dvec3(-20, y, -20), c + glm::dvec3(20, y, -20), c + glm::dvec3(-20, y, 20));
  ClipPolygon small_whole = small;
  small_whole.extent = ClipExtent::WholePlane;
  std::vector<Case> cases = {{0, 0, Cut::None},
                             {40, 20, Cut::None},
                             {-70, 10, Cut::None},
                             {150, -30, Cut::None},
                             {20, 10, Cut::Large},
                             {-35, 25, Cut::Large},
                             {0, 0, Cut::Large},
                             {25, 15, Cut::SmallWholePlane},
                             {80, 5, Cut::SmallWholePlane},
                             {-100, -20, Cut::SmallWholePlane},
                             // Exactly edge-on, as the standard L and R views see a coronal
                             // plane: the side the normal points to stays in every view.
                             {90, 0, Cut::SmallWholePlane},
                             {-90, 0, Cut::SmallWholePlane},
                             // The polygon alone (the surfaces' shader, the CPU ray cast's
                             // spans, the GPU ray cast's shader); edge-on it cuts nothing.
                             {25, 15, Cut::SmallPolygon},
                             {-60, 30, Cut::SmallPolygon},
                             {90, 0, Cut::SmallPolygon}};
  std::size_t whole_plane_pixels = 0, polygon_pixels = 0;
  for (const Case& k : cases) {
    const View v = View::anterior(size, size, pixel_mm).orbited(k.azimuth, k.elevation);
    std::optional<ClipPolygon> clip;
    if (k.cut == Cut::Large) clip = large;
    if (k.cut == Cut::SmallWholePlane) clip = small_whole;
    if (k.cut == Cut::SmallPolygon) clip = small;
    bsr.set_view(v);
    view.set_view(v);
    bsr.set_clip(clip);
    view.set_clip(clip);
    const Frame& a = bsr.render();
    const Frame b = view.render_offscreen();
    const Agreement r = agree(a, b);
    std::printf("%s view %g,%g%s: %.2f %% of %zu silhouette pixels agree\n",
                vtk::to_string(GetParam()), k.azimuth, k.elevation, to_string(k.cut),
                100.0 * r.fraction, r.silhouette);
    EXPECT_GT(r.silhouette, static_cast<std::size_t>(size * size / 10));  // a head, not a speck
    EXPECT_GE(r.fraction, kMinAgreement) << vtk::to_string(GetParam()) << " at " << k.azimuth << ","
                                         << k.elevation << to_string(k.cut);
    if (r.fraction < kMinAgreement) {
      save_on_failure(a, b,
                      std::string("agreement_") + vtk::to_string(GetParam()) + "_" +
                          std::to_string(static_cast<int>(k.azimuth)) + "_" +
                          std::to_string(static_cast<int>(k.elevation)));
    }
    // How much of the inside the VTK view shows (pixels of substances other than the
    // outermost, substance 0): what the cut opened.
    if (k.azimuth == 25 && (k.cut == Cut::SmallWholePlane || k.cut == Cut::SmallPolygon)) {
      std::size_t cut = 0;
      for (std::size_t p = 0; p < b.pixel_count(); ++p) {
        cut += b.substance[p] != Frame::kNoSubstance && b.substance[p] != 0 ? 1 : 0;
      }
      (k.cut == Cut::SmallWholePlane ? whole_plane_pixels : polygon_pixels) = cut;
    }
  }
  // The polygon opens only its own 40 mm window: far fewer inner pixels than the plane.
  std::printf("%s inner substances on screen at 25,15: whole plane %zu px, polygon %zu px\n",
              vtk::to_string(GetParam()), whole_plane_pixels, polygon_pixels);
  EXPECT_GT(polygon_pixels, 0u);
  EXPECT_LT(2 * polygon_pixels, whole_plane_pixels);
}

INSTANTIATE_TEST_SUITE_P(Methods, Agreement3, every_vtk_method(), vtk_method_name);

}  // namespace
}  // namespace bsr::test
