// The clip polygon: original intensities on the cut, permeability, degenerate polygons.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "bsr/error.hpp"
#include "bsr/shading.hpp"
#include "frame_bits.hpp"
#include "scene.hpp"

namespace bsr::test {
namespace {

class Clip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new Scene(make_scene(120, 144, 132, glm::dvec3(1.0))); }
  static void TearDownTestSuite() { delete scene_; }
  void SetUp() override {
    subs = scene_->substances;
    for (auto& s : subs) {
      s.center = 0.45f;  // a window that is not the identity, to see it applied
      s.window = 0.6f;
    }
    renderer = std::make_unique<Renderer>(scene_->volume, subs);
    view = View::anterior(200, 200, 0.9).orbited(35, 25);
    renderer->set_view(view);
    const glm::dvec3 c = scene_->volume->center_world();
    // A coronal rectangle through the centre, larger than the head.
    through_centre = ClipPolygon::from_plane_widget(
        c + glm::dvec3(-120, 0, -120), c + glm::dvec3(120, 0, -120), c + glm::dvec3(-120, 0, 120));
  }
  const Volume& vol() const { return *scene_->volume; }

  static Scene* scene_;
  std::vector<Substance> subs;
  std::unique_ptr<Renderer> renderer;
  View view;
  ClipPolygon through_centre;
};
Scene* Clip::scene_ = nullptr;

// The plane point under a pixel, found independently of the renderer.
bool plane_point(const View& v, const Volume& vol, const glm::dvec3& p0, const glm::dvec3& n, int x,
                 int y, glm::dvec3& out) {
  const glm::dvec3 o =
      vol.center_world() +
      glm::transpose(v.rotation) * glm::dvec3((x + 0.5 - 0.5 * v.width) * v.pixel_mm,
                                              (y + 0.5 - 0.5 * v.height) * v.pixel_mm, 0.0);
  const double denom = glm::dot(v.forward(), n);
  if (std::abs(denom) < 1e-12) return false;
  out = o + (glm::dot(p0 - o, n) / denom) * v.forward();
  return true;
}

// Through the centre (on a boundary between voxel layers) and 7.3 mm off it (not).
TEST_F(Clip, CutThroughTheCentreShowsWindowedIntensities) {
  for (const double shift : {0.0, 7.3}) {
    ClipPolygon polygon = through_centre;
    for (auto& v : polygon.vertices) v.y += shift;
    renderer->set_clip(polygon);
    const Frame& f = renderer->render();
    const auto [lo, hi] = std::minmax_element(vol().intensity.begin(), vol().intensity.end());
    const glm::dvec3 n(0, 1, 0);
    long interior = 0, within = 0, right_substance = 0;
    for (int y = 0; y < view.height; ++y) {
      for (int x = 0; x < view.width; ++x) {
        glm::dvec3 w;
        if (!plane_point(view, vol(), polygon.vertices[0], n, x, y, w)) continue;
        // The nearest voxel; where the plane lies on a boundary between two voxel layers
        // (a tie, as for this plane through the centre of an even grid) either is nearest.
        const glm::dvec3 exact = vol().world_to_index(w);
        std::vector<glm::dvec3> candidates{glm::round(exact)};
        for (int a = 0; a < 3; ++a) {
          if (std::abs(exact[a] - std::floor(exact[a]) - 0.5) < 1e-6) {
            const std::size_t count = candidates.size();
            for (std::size_t c = 0; c < count; ++c) {
              glm::dvec3 other = candidates[c];
              other[a] = std::floor(exact[a]) + (other[a] > exact[a] ? 0.0 : 1.0);
              candidates.push_back(other);
            }
          }
        }
        const std::size_t p = static_cast<std::size_t>(y) * view.width + x;
        bool counted = false, ok = false;
        std::uint16_t label = 0;
        for (const glm::dvec3& ijk : candidates) {
          const glm::dvec3 dims(static_cast<double>(vol().dims[0]),
                                static_cast<double>(vol().dims[1]),
                                static_cast<double>(vol().dims[2]));
          if (glm::any(glm::lessThan(ijk, glm::dvec3(0.0))) || ijk.x >= dims.x || ijk.y >= dims.y ||
              ijk.z >= dims.z) {
            continue;
          }
          const auto idx = static_cast<std::size_t>(ijk.x + dims.x * (ijk.y + dims.y * ijk.z));
          if (vol().labels[idx] == 0) continue;  // the plane is in the air here: nothing to paint
          counted = true;
          label = label == 0 ? vol().labels[idx] : label;
          const Substance& s = subs[vol().labels[idx] - 1u];
          const float norm = (vol().intensity[idx] - *lo) / (*hi - *lo);
          const int expected =
              static_cast<int>(std::lround(255.0f * apply_window(norm, s.center, s.window)));
          bool match = true;
          for (int c = 0; c < 3; ++c)
            match = match && std::abs(int(f.rgba[p * 4 + c]) - expected) <= 1;
          if (match) {
            ok = true;
            label = vol().labels[idx];
          }
        }
        if (!counted) continue;
        ++interior;
        within += ok ? 1 : 0;
        right_substance += f.substance[p] == label - 1 ? 1 : 0;
      }
    }
    const double frac = static_cast<double>(within) / static_cast<double>(interior);
    std::printf(
        "cut %.1f mm from the centre: %ld interior px, %.2f%% within one grey level, %.2f%% "
        "name the cut substance\n",
        shift, interior, 100.0 * frac,
        100.0 * static_cast<double>(right_substance) / static_cast<double>(interior));
    ASSERT_GT(interior, 5000);
    EXPECT_GE(frac, 0.99);
    EXPECT_GE(static_cast<double>(right_substance) / static_cast<double>(interior), 0.99);
  }
}

TEST_F(Clip, NonPermeableSubstanceInFrontStays) {
  Substance skin = subs[0];
  skin.permeable = false;
  renderer->set_substance(0, skin);
  const Frame unclipped = renderer->render();
  renderer->set_clip(through_centre);
  const Frame& clipped = renderer->render();
  long skin_px = 0, same = 0;
  for (std::size_t p = 0; p < unclipped.pixel_count(); ++p) {
    if (unclipped.substance[p] != 0) continue;
    ++skin_px;
    same +=
        std::equal(&clipped.rgba[p * 4], &clipped.rgba[p * 4 + 4], &unclipped.rgba[p * 4]) ? 1 : 0;
  }
  ASSERT_GT(skin_px, 10000);
  EXPECT_EQ(same, skin_px);
  // With the skin permeable again, the same polygon opens the head.
  skin.permeable = true;
  renderer->set_substance(0, skin);
  const Frame& opened = renderer->render();
  long changed = 0;
  for (std::size_t p = 0; p < unclipped.pixel_count(); ++p) {
    changed += unclipped.substance[p] == 0 && opened.substance[p] != 0 ? 1 : 0;
  }
  EXPECT_GT(changed, skin_px / 2);
}

// Pixels nothing covers show the background: compositing writes the screen tiles no
// substance covers apart from its loops (bsr_core/src/compositing_stage.cpp), so both must
// give the background's bytes, no depth, no substance and no voxel; with and without a cut,
// with every substance opaque (the nearest-entry paths) and with the skin translucent (the
// general loop). The view is zoomed out so that most tiles are empty.
TEST_F(Clip, PixelsNothingCoversShowTheBackground) {
  // Each channel's 255 * c lies far from a rounding boundary: 51, 102 and 153.
  renderer->set_background(glm::vec3(0.2f, 0.4f, 0.6f));
  const std::uint8_t want[4] = {51, 102, 153, 0};
  renderer->set_view(View::anterior(256, 256, 1.6).orbited(35, 25));
  constexpr int kTile = 32;  // compositing's screen tile
  long in_empty_tiles = 0, in_covered_tiles = 0, wrong = 0;
  for (const bool cut : {false, true}) {
    for (const float skin_opacity : {1.0f, 0.5f}) {
      Substance skin = subs[0];
      skin.opacity = skin_opacity;
      renderer->set_substance(0, skin);
      if (cut) {
        renderer->set_clip(through_centre);
      } else {
        renderer->set_clip(std::nullopt);
      }
      const Frame& f = renderer->render();
      std::vector<char> covered(
          static_cast<std::size_t>((f.width / kTile + 1) * (f.height / kTile + 1)));
      const auto tile = [&](std::size_t p) {
        const auto x = static_cast<int>(p % f.width), y = static_cast<int>(p / f.width);
        return static_cast<std::size_t>((y / kTile) * (f.width / kTile + 1) + x / kTile);
      };
      for (std::size_t p = 0; p < f.pixel_count(); ++p) {
        if (f.substance[p] != Frame::kNoSubstance) covered[tile(p)] = 1;
      }
      for (std::size_t p = 0; p < f.pixel_count(); ++p) {
        if (f.substance[p] != Frame::kNoSubstance) continue;
        (covered[tile(p)] ? in_covered_tiles : in_empty_tiles) += 1;
        wrong += !std::equal(want, want + 4, &f.rgba[p * 4]) || f.voxel[p] != Frame::kNoVoxel ||
                 !std::isinf(f.depth_mm[p]);
      }
    }
  }
  std::printf("background pixels: %ld in empty tiles, %ld in covered ones, %ld wrong\n",
              in_empty_tiles, in_covered_tiles, wrong);
  EXPECT_GT(in_empty_tiles, 10000);
  EXPECT_GT(in_covered_tiles, 1000);
  EXPECT_EQ(wrong, 0);
}

// Compositing rasterises the plane only over the projection of the box that holds every
// substance's voxels (clip_raster.cpp), which its surface voxels bound because a voxel on the
// grid's border is a surface voxel. A substance that fills the grid to five of its faces, cut
// through its border column by a plane tilted to the view, must show its cut wherever the
// plane passes through it.
TEST(ClipRaster, ASubstanceFillingTheGridToItsBorderShowsItsWholeCut) {
  auto v = std::make_shared<Volume>();
  v->dims[0] = 40;
  v->dims[1] = 36;
  v->dims[2] = 32;
  v->spacing = glm::dvec3(1.0, 1.0, 1.5);
  v->origin = glm::dvec3(-20.0, -18.0, -24.0);
  v->labels.assign(static_cast<std::size_t>(v->voxel_count()), 0);
  for (std::int64_t z = 0; z < v->dims[2]; ++z) {
    for (std::int64_t y = 0; y < v->dims[1]; ++y) {
      for (std::int64_t x = 0; x < 12; ++x) {  // the slab x < 12, whole in y and z
        v->labels[static_cast<std::size_t>(x + v->dims[0] * (y + v->dims[1] * z))] = 1;
      }
    }
  }
  Substance slab;
  slab.name = "slab";
  slab.label = 1;
  Renderer r(v, {slab});
  const View view = View::anterior(160, 160, 0.5).orbited(30, 20);
  r.set_view(view);
  // The plane x = -20 mm, through the centres of the border column x = 0, a square larger
  // than the grid.
  const glm::dvec3 n(1.0, 0.0, 0.0), p0(-20.0, 0.0, 0.0);
  r.set_clip(ClipPolygon::from_plane_widget(
      p0 + glm::dvec3(0, -60, -60), p0 + glm::dvec3(0, 60, -60), p0 + glm::dvec3(0, -60, 60)));
  const Frame& f = r.render();
  long through = 0, shown = 0;
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x) {
      glm::dvec3 w;
      if (!plane_point(view, *v, p0, n, x, y, w)) continue;
      const glm::dvec3 exact = v->world_to_index(w);
      const glm::dvec3 ijk = glm::round(exact);
      // Away from the voxel layers' boundaries, where either neighbour may be the nearest.
      if (glm::any(glm::greaterThan(glm::abs(exact - ijk), glm::dvec3(0.45)))) continue;
      const glm::ivec3 i(ijk);
      if (i.x < 0 || i.y < 0 || i.z < 0 || i.x >= 12 || i.y >= 36 || i.z >= 32) continue;
      ++through;
      const std::int64_t voxel = i.x + 40 * (i.y + std::int64_t{36} * i.z);
      const std::size_t p = static_cast<std::size_t>(y) * view.width + x;
      shown += f.substance[p] == 0 && f.voxel[p] == voxel ? 1 : 0;
    }
  }
  std::printf("the plane passes through the slab at %ld pixels; its cut shows at %ld\n", through,
              shown);
  ASSERT_GT(through, 2000);
  EXPECT_EQ(shown, through);
}

// Compositing keeps the tiles it wrote whole as background and does not write them again
// while they stay so (compositing_stage.cpp, CompositeKept). A renderer taken through new
// views, zooms, a background change, a new size, normals on and a clip must give at each
// step the bits of a renderer that renders that state first.
TEST_F(Clip, KeptBackgroundTilesGiveAFreshRenderersBits) {
  struct Step {
    View view;
    glm::vec3 background;
    bool normals, clipped;
  };
  const View far_view = View::anterior(256, 256, 1.6).orbited(35, 25);
  const std::vector<Step> steps = {
      {far_view, glm::vec3(0.2f, 0.4f, 0.6f), false, false},
      {far_view.orbited(40, -10), glm::vec3(0.2f, 0.4f, 0.6f), false, false},
      {View::anterior(256, 256, 0.6).orbited(80, 5), glm::vec3(0.2f, 0.4f, 0.6f), false, false},
      {far_view, glm::vec3(0.2f, 0.4f, 0.6f), false, false},
      {far_view, glm::vec3(0.0f), false, false},
      {View::anterior(200, 180, 1.6).orbited(35, 25), glm::vec3(0.0f), false, false},
      {View::anterior(200, 180, 1.6).orbited(35, 25), glm::vec3(0.0f), true, false},
      {far_view, glm::vec3(0.0f), true, true},
      {far_view, glm::vec3(0.0f), false, false},
  };
  Renderer kept(scene_->volume, subs);
  int step = 0;
  for (const Step& st : steps) {
    kept.set_view(st.view);
    kept.set_background(st.background);
    kept.set_output_normals(st.normals);
    kept.set_clip(st.clipped ? std::optional<ClipPolygon>(through_centre) : std::nullopt);
    Renderer fresh(scene_->volume, subs);
    fresh.set_view(st.view);
    fresh.set_background(st.background);
    fresh.set_output_normals(st.normals);
    fresh.set_clip(st.clipped ? std::optional<ClipPolygon>(through_centre) : std::nullopt);
    const Frame& a = kept.render();
    const Frame& b = fresh.render();
    expect_same_bits(a, b, "step " + std::to_string(step++));
  }
}

TEST_F(Clip, ClipColourPaintsTheCut) {
  ClipPolygon p = through_centre;
  p.paint = ClipPaint::Colour;
  p.colour = glm::vec3(0.0f, 1.0f, 0.0f);
  renderer->set_clip(p);
  const Frame& f = renderer->render();
  long green = 0;
  for (std::size_t i = 0; i < f.pixel_count(); ++i) {
    green += f.rgba[i * 4] == 0 && f.rgba[i * 4 + 1] == 255 && f.rgba[i * 4 + 2] == 0 ? 1 : 0;
  }
  EXPECT_GT(green, 5000);
}

TEST_F(Clip, EdgeOnOutsideAndDegeneratePolygonsAreWellDefined) {
  const Frame unclipped = renderer->render();
  const glm::dvec3 c = vol().center_world();
  std::vector<ClipPolygon> cases;
  // Edge-on: the plane contains the view direction.
  const glm::dvec3 r = view.right(), f = view.forward();
  cases.push_back(ClipPolygon::from_plane_widget(
      c - 100.0 * r - 100.0 * f, c + 100.0 * r - 100.0 * f, c - 100.0 * r + 100.0 * f));
  // Entirely between the viewer and the volume: nothing lies in front of it.
  const double before = -2.0 * vol().bounding_radius_mm();
  const glm::dvec3 d = view.down();
  cases.push_back(ClipPolygon::from_plane_widget(c + before * f - 100.0 * r - 100.0 * d,
                                                 c + before * f + 100.0 * r - 100.0 * d,
                                                 c + before * f - 100.0 * r + 100.0 * d));
  // Beside the volume, projecting outside its footprint.
  cases.push_back(
      ClipPolygon::from_plane_widget(c + 400.0 * r, c + 420.0 * r, c + 400.0 * r + 20.0 * d));
  // Zero area.
  ClipPolygon degenerate;
  degenerate.vertices = {c, c, c + glm::dvec3(1, 0, 0)};
  cases.push_back(degenerate);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    renderer->set_clip(cases[i]);
    const Frame& out = renderer->render();
    EXPECT_TRUE(out.rgba == unclipped.rgba) << "case " << i;
    for (float z : out.depth_mm) ASSERT_FALSE(std::isnan(z)) << "case " << i;
  }
}

// The largest distance in front of the plane (toward the viewer, or along n as given where
// toward_viewer is false) of a voxel centre that the frame shows, over the pixels of permeable
// substances; and how many such pixels lie more than margin_mm in front.
struct FrontOfPlane {
  double max_mm = -1e300;
  long pixels = 0;
};
FrontOfPlane front_of_plane(const Frame& f, const Volume& vol, const std::vector<Substance>& subs,
                            const glm::dvec3& p0, glm::dvec3 n, const View& v, double margin_mm,
                            bool toward_viewer = true) {
  if (toward_viewer && glm::dot(n, v.forward()) > 0.0) n = -n;
  FrontOfPlane out;
  for (std::size_t p = 0; p < f.pixel_count(); ++p) {
    if (f.voxel[p] < 0 || f.substance[p] < 0 || !subs[f.substance[p]].permeable) continue;
    const auto i = static_cast<std::size_t>(f.voxel[p]);
    const glm::dvec3 ijk(static_cast<double>(i % vol.dims[0]),
                         static_cast<double>((i / vol.dims[0]) % vol.dims[1]),
                         static_cast<double>(i / (vol.dims[0] * vol.dims[1])));
    const double d = glm::dot(vol.index_to_world(ijk) - p0, n);
    out.max_mm = std::max(out.max_mm, d);
    out.pixels += d > margin_mm ? 1 : 0;
  }
  return out;
}

// A whole-plane cut removes the half-space in front of its plane however small its polygon,
// like a VTK clipping plane, and also seen almost edge-on, where the polygon's projection is a
// sliver; the paper's polygon cut leaves what lies outside the polygon's projection.
TEST_F(Clip, AWholePlaneCutRemovesTheHalfSpaceInFrontOfItsPlane) {
  const glm::dvec3 c = vol().center_world();
  // A 10 mm square through the centre, far smaller than the head's cross-section.
  const ClipPolygon small =
      ClipPolygon::from_plane_widget(c, c + glm::dvec3(10, 0, 0), c + glm::dvec3(0, 0, 10));
  ClipPolygon whole = small;
  whole.extent = ClipExtent::WholePlane;
  const glm::dvec3 n(0, 1, 0);
  // A shown voxel centre lies at most half a voxel's diagonal in front of the plane: the cut
  // is decided per pixel at the voxel's splatted depth, not at its centre.
  const double margin = 0.5 * std::sqrt(3.0) + 1e-3;
  for (const View& v : {view, View::anterior(200, 200, 0.9).orbited(89.5, 10),
                        View::anterior(200, 200, 0.9).orbited(-91.0, -20)}) {
    renderer->set_view(v);
    renderer->set_clip(small);
    const FrontOfPlane poly = front_of_plane(renderer->render(), vol(), subs, c, n, v, margin);
    renderer->set_clip(whole);
    const FrontOfPlane half = front_of_plane(renderer->render(), vol(), subs, c, n, v, margin);
    std::printf(
        "[ whole plane ] orbit view: polygon cut shows %ld px in front of the plane, "
        "whole plane %ld (largest %.2f mm, bound %.2f)\n",
        poly.pixels, half.pixels, half.max_mm, margin);
    EXPECT_GT(poly.pixels, 1000);
    EXPECT_EQ(half.pixels, 0);
    EXPECT_GT(half.max_mm, -margin);  // the cut surface itself is shown
  }
  // The same plane and the same whole-plane cut from a polygon far outside the grid. The
  // plane lies 0.3 mm off the voxel layers' boundaries, so that no voxel ties with it: two
  // polygons place one plane up to rounding.
  const glm::dvec3 off(0.0, 0.3, 0.0);
  for (auto& p : whole.vertices) p += off;
  renderer->set_view(view);
  renderer->set_clip(whole);
  const Frame near_polygon = renderer->render();
  ClipPolygon far = ClipPolygon::from_plane_widget(
      c + glm::dvec3(500, 0, 500), c + glm::dvec3(510, 0, 500), c + glm::dvec3(500, 0, 510));
  for (auto& p : far.vertices) p += off;
  renderer->set_clip(far);
  const Frame far_polygon_cut = renderer->render();
  EXPECT_TRUE(far_polygon_cut.rgba != near_polygon.rgba);  // as a polygon it cuts nothing here
  far.extent = ClipExtent::WholePlane;
  renderer->set_clip(far);
  const Frame& far_whole = renderer->render();
  long differ = 0;
  for (std::size_t p = 0; p < near_polygon.pixel_count(); ++p) {
    differ += near_polygon.substance[p] != far_whole.substance[p] ? 1 : 0;
  }
  std::printf("[ whole plane ] two polygons on one plane: %ld px of %zu differ\n", differ,
              near_polygon.pixel_count());
  EXPECT_EQ(differ, 0);
}

// Seen exactly edge-on (a standard L or R view of a coronal plane), "in front of the plane" is
// no side: a whole-plane cut keeps the side the polygon's normal points to, as the VTK views'
// plane does (ClipPolygon::kEdgeOnCosine), and removes the other whole.
TEST_F(Clip, AWholePlaneSeenEdgeOnKeepsTheSideItsNormalPointsTo) {
  const glm::dvec3 c = vol().center_world();
  ClipPolygon whole = through_centre;
  whole.extent = ClipExtent::WholePlane;
  const glm::dvec3 n = glm::normalize(
      glm::cross(whole.vertices[1] - whole.vertices[0], whole.vertices[3] - whole.vertices[0]));
  const double margin = 0.5 * std::sqrt(3.0) + 1e-3;
  for (const double azimuth : {90.0, -90.0}) {
    const View v = View::anterior(200, 200, 0.9).orbited(azimuth, 0.0);
    ASSERT_LT(std::abs(glm::dot(v.forward(), n)), ClipPolygon::kEdgeOnCosine);
    renderer->set_view(v);
    renderer->set_clip(std::nullopt);
    // Pixels showing voxels on the side the normal points away from (-n), and on its own.
    const FrontOfPlane before =
        front_of_plane(renderer->render(), vol(), subs, c, -n, v, margin, false);
    renderer->set_clip(whole);
    const Frame& f = renderer->render();
    const FrontOfPlane removed = front_of_plane(f, vol(), subs, c, -n, v, margin, false);
    const FrontOfPlane kept = front_of_plane(f, vol(), subs, c, n, v, margin, false);
    std::printf(
        "[ edge-on ] azimuth %+.0f: %ld px on the removed side before the cut, %ld "
        "after; %ld on the kept side\n",
        azimuth, before.pixels, removed.pixels, kept.pixels);
    EXPECT_GT(before.pixels, 5000);
    EXPECT_EQ(removed.pixels, 0);
    EXPECT_GT(kept.pixels, 5000);
  }
}

// What a viewer says about the pixel under the cursor: the frame's voxel and substance, the
// normal stored for that voxel, and the intensity there.
TEST_F(Clip, PixelQueriesNameTheVoxelUnderTheCursor) {
  RendererOptions opt;
  opt.output_normals = true;
  Renderer r(scene_->volume, subs, opt);
  r.set_view(view);
  r.set_clip(through_centre);
  const Frame& f = r.render();
  const glm::dvec3 forward = view.forward();
  int surfaces = 0, cuts = 0;
  for (std::size_t p = 0; p < f.pixel_count(); ++p) {
    if (f.substance[p] < 0) continue;
    const auto s = static_cast<std::size_t>(f.substance[p]);
    ASSERT_EQ(vol().labels[static_cast<std::size_t>(f.voxel[p])], subs[s].label);
    const glm::dvec3 pixel_normal(f.normal[p]);
    // Cut pixels carry the plane's own normal, (0, +-1, 0) exactly; decoded 16-bit surface
    // normals are never that exact.
    if (std::abs(pixel_normal.x) < 1e-7 && std::abs(pixel_normal.z) < 1e-7) {
      // The cut (a coronal plane): its colour is the voxel's windowed intensity.
      const float g =
          apply_window(r.normalised_intensity(f.voxel[p]), subs[s].center, subs[s].window);
      EXPECT_NEAR(f.rgba[p * 4], 255.0f * g, 1.0f);
      ++cuts;
      continue;
    }
    // A surface: the stored normal, turned to the viewer, is the frame's.
    glm::dvec3 stored(r.stored_normal(s, f.voxel[p]));
    if (glm::dot(stored, forward) > 0.0) stored = -stored;
    EXPECT_LT(glm::length(stored - pixel_normal), 1e-5);
    ++surfaces;
  }
  EXPECT_GT(surfaces, 1000);
  EXPECT_GT(cuts, 1000);
  EXPECT_THROW(r.stored_normal(0, 0), Error);  // voxel 0 is air, no surface voxel of skin
}

}  // namespace
}  // namespace bsr::test
