// The dirty-stage model of docs/ARCHITECTURE.md ("Dirty stages"): each change re-runs only the
// stages it invalidates.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "scene.hpp"

namespace bsr::test {
namespace {

// The share of projected voxels the splat must skip as hidden on this scene and view:
// measured 57.5 % (the nearest-slice-first walk finds most occluders first); 0 without the skip.
constexpr double kMinOccludedShare = 0.5;

class DirtyStages : public ::testing::Test {
 protected:
  void SetUp() override {
    scene = make_scene(64, 76, 70, glm::dvec3(1.0));
    renderer = std::make_unique<Renderer>(scene.volume, scene.substances);
    view = View::anterior(96, 96, 1.0).orbited(25, 15);
    renderer->set_view(view);
    renderer->render();
    renderer->reset_stats();
  }
  std::uint64_t runs(Stage s) const { return renderer->stats()[s].runs; }
  std::size_t visible_count() const {
    std::size_t n = 0;
    for (const auto& s : renderer->substances()) n += s.visible ? 1 : 0;
    return n;
  }
  void expect_runs(std::uint64_t surfaces, std::uint64_t projection, std::uint64_t shading,
                   std::uint64_t compositing) {
    EXPECT_EQ(runs(Stage::Surfaces), surfaces);
    EXPECT_EQ(runs(Stage::Projection), projection);
    EXPECT_EQ(runs(Stage::Splatting), projection);  // splatting runs with projection
    EXPECT_EQ(runs(Stage::Shading), shading);
    EXPECT_EQ(runs(Stage::Compositing), compositing);
    renderer->reset_stats();
  }
  Substance sub(std::size_t i) const { return renderer->substances()[i]; }

  Scene scene;
  std::unique_ptr<Renderer> renderer;
  View view;
};

TEST_F(DirtyStages, NothingChangedRunsNothing) {
  renderer->render();
  expect_runs(0, 0, 0, 0);
}

TEST_F(DirtyStages, OpacityColourPermeabilityAndWindowOnlyRecomposite) {
  Substance s = sub(0);
  s.opacity = 0.4f;
  renderer->set_substance(0, s);
  const Frame before = renderer->render();
  expect_runs(0, 0, 0, 1);
  s.colour = glm::vec3(0.1f, 0.9f, 0.2f);
  renderer->set_substance(0, s);
  const Frame& after = renderer->render();
  expect_runs(0, 0, 0, 1);
  EXPECT_NE(before.rgba, after.rgba);  // the recomposite really changed the picture
  s.permeable = false;
  s.center = 0.3f;
  s.window = 0.2f;
  renderer->set_substance(0, s);
  renderer->render();
  expect_runs(0, 0, 0, 1);
}

// The bench times frames without normals and takes them from one frame more.
TEST_F(DirtyStages, NormalsOnAndOffOnlyRecomposite) {
  const Frame without = renderer->render();
  ASSERT_TRUE(without.normal.empty());
  renderer->set_output_normals(true);
  const Frame with = renderer->render();
  expect_runs(0, 0, 0, 1);
  ASSERT_EQ(with.normal.size(), with.pixel_count());
  long shown = 0, unit = 0;
  for (std::size_t p = 0; p < with.pixel_count(); ++p) {
    if (with.substance[p] < 0) continue;
    ++shown;
    unit += std::abs(glm::length(with.normal[p]) - 1.0f) < 1e-3f ? 1 : 0;
  }
  ASSERT_GT(shown, 1000);
  EXPECT_EQ(unit, shown);
  EXPECT_EQ(with.rgba, without.rgba);  // the picture itself does not change
  renderer->set_output_normals(true);  // no change: nothing runs
  renderer->render();
  expect_runs(0, 0, 0, 0);
  renderer->set_output_normals(false);
  EXPECT_TRUE(renderer->render().normal.empty());
  expect_runs(0, 0, 0, 1);
}

TEST_F(DirtyStages, HidingRunsNoProjectionAndShowingProjectsOnlyThatSubstanceOncePerView) {
  Substance skin = sub(0);
  skin.visible = false;
  renderer->set_substance(0, skin);
  renderer->render();
  expect_runs(0, 0, 0, 1);
  // Its buffers still belong to this view: showing it again needs no projection.
  skin.visible = true;
  renderer->set_substance(0, skin);
  renderer->render();
  expect_runs(0, 0, 0, 1);
  // Hidden while the view changes, it is skipped; shown afterwards, it alone is projected.
  skin.visible = false;
  renderer->set_substance(0, skin);
  renderer->set_view(view.orbited(10, 0));
  renderer->render();
  expect_runs(0, visible_count(), visible_count(), 1);
  skin.visible = true;
  renderer->set_substance(0, skin);
  renderer->render();
  expect_runs(0, 1, 1, 1);
  renderer->render();
  expect_runs(0, 0, 0, 0);
}

TEST_F(DirtyStages, ClipMovesRunNoProjectionAndNoShading) {
  const glm::dvec3 c = scene.volume->center_world();
  for (int step = 0; step < 5; ++step) {
    const double y = c.y - 20.0 + 8.0 * step;
    renderer->set_clip(ClipPolygon::from_plane_widget(
        {c.x - 60, y, c.z - 60}, {c.x + 60, y, c.z - 60}, {c.x - 60, y, c.z + 60}));
    renderer->render();
    expect_runs(0, 0, 0, 1);
  }
}

TEST_F(DirtyStages, RotationProjectsEachVisibleSubstanceExactlyOnce) {
  renderer->set_view(view.orbited(1, 0));
  renderer->render();
  expect_runs(0, visible_count(), visible_count(), 1);
  Substance s = sub(2);
  s.visible = false;
  renderer->set_substance(2, s);
  renderer->set_view(view.orbited(2, 0));
  renderer->render();
  expect_runs(0, visible_count(), visible_count(), 1);
}

TEST_F(DirtyStages, ReflectivityReshadesOneSubstanceCharacterRecomputesItsNormals) {
  Substance s = sub(1);
  s.ambient = 0.3f;
  s.specular_exponent = 40.0f;
  renderer->set_substance(1, s);
  renderer->render();
  expect_runs(0, 0, 1, 1);
  s.character = SurfaceCharacter::Rough;
  renderer->set_substance(1, s);
  renderer->render();
  // And re-projects it: the default Surface footprint splats by the normals and offsets.
  expect_runs(1, 1, 1, 1);
}

TEST_F(DirtyStages, LightReshadesEveryVisibleSubstance) {
  Light light;
  light.attenuation = false;
  renderer->set_light(light);
  renderer->render();
  expect_runs(0, 0, visible_count(), 1);
}

TEST_F(DirtyStages, OutputSizeIsANewView) {
  View bigger = view;
  bigger.width = 120;
  renderer->set_view(bigger);
  const Frame& f = renderer->render();
  EXPECT_EQ(f.width, 120);
  expect_runs(0, visible_count(), visible_count(), 1);
}

// The splat skips a projected voxel whose footprint already holds nearer depths of its own
// substance: the far side of each closed shell, behind its near side.
TEST_F(DirtyStages, HiddenVoxelsAreSkippedInSplatting) {
  renderer->set_view(view.orbited(10, 5));
  renderer->render();
  const Stats& st = renderer->stats();
  const double share =
      static_cast<double>(st.voxels_occluded) / static_cast<double>(st.voxels_projected);
  std::printf("projected %llu, skipped as hidden %llu (%.1f %%)\n",
              static_cast<unsigned long long>(st.voxels_projected),
              static_cast<unsigned long long>(st.voxels_occluded), 100.0 * share);
  EXPECT_LT(st.voxels_occluded, st.voxels_projected);
  EXPECT_GT(share, kMinOccludedShare);
}

}  // namespace
}  // namespace bsr::test
