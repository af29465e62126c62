// Bad input: an exception with a clear message, and nothing rendered from it.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "bsr/error.hpp"
#include "scene.hpp"

namespace bsr::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Volume small_volume() {
  Volume v;
  v.dims[0] = v.dims[1] = v.dims[2] = 4;
  v.labels.assign(64, 1);
  v.intensity.assign(64, 10.0f);
  v.intensity_type = ScalarType::Float32;
  return v;
}

std::vector<Substance> one_substance() {
  Substance s;
  s.name = "thing";
  s.label = 1;
  return {s};
}

// Expects bsr::Error whose message contains `needle`.
template <typename F>
void expect_error(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' does not mention '" << needle << "'";
  }
}

void expect_volume_refused(const Volume& v, const std::string& needle) {
  expect_error([&] { Renderer r(std::make_shared<const Volume>(v), one_substance()); }, needle);
}

TEST(Validation, RefusesBadDimensions) {
  for (std::int64_t bad : {0LL, -3LL}) {
    Volume v = small_volume();
    v.dims[1] = bad;
    expect_volume_refused(v, "dimension y");
  }
}

TEST(Validation, RefusesBadSpacing) {
  for (double bad : {0.0, -1.0, kNaN, kInf}) {
    Volume v = small_volume();
    v.spacing.z = bad;
    expect_volume_refused(v, "spacing z");
  }
}

TEST(Validation, RefusesMismatchedArrays) {
  Volume v = small_volume();
  v.intensity.resize(63);
  expect_volume_refused(v, "63 intensities");
  Volume w = small_volume();
  w.labels.resize(65);
  expect_volume_refused(w, "65 labels");
}

TEST(Validation, RefusesBadDirectionAndOrigin) {
  Volume v = small_volume();
  v.direction[2] = glm::dvec3(0.0);
  expect_volume_refused(v, "singular");
  Volume w = small_volume();
  w.origin.x = kNaN;
  expect_volume_refused(w, "origin");
}

TEST(Validation, RefusesBadSubstances) {
  auto vol = std::make_shared<const Volume>(small_volume());
  auto subs = one_substance();
  subs[0].opacity = 1.5f;
  expect_error([&] { Renderer r(vol, subs); }, "opacity");
  subs = one_substance();
  subs[0].label = 0;
  expect_error([&] { Renderer r(vol, subs); }, "label 0");
  subs = one_substance();
  subs.push_back(subs[0]);
  expect_error([&] { Renderer r(vol, subs); }, "share label 1");
}

// libgomp crashed making 100,000 threads (`render --threads 100000`, SIGSEGV): the count is
// held to 0 (all) .. 1024 where the renderer is made, before any thread exists.
TEST(Validation, RefusesThreadCountsNoMachineHas) {
  auto vol = std::make_shared<const Volume>(small_volume());
  for (int bad : {-1, 1025, 100000}) {
    RendererOptions o;
    o.threads = bad;
    expect_error([&] { Renderer r(vol, one_substance(), o); }, "thread count");
  }
  RendererOptions o;
  o.threads = 1024;
  EXPECT_NO_THROW(Renderer(vol, one_substance(), o));
}

// The phantom is bounded as a file is: 2000^3 voxels (48 GB) is refused before any memory is
// taken, and a noise that is no fraction of the range (NaN rendered, and -1) is refused.
TEST(Validation, PhantomsAreBoundedAsFilesAre) {
  expect_error([] { make_scene(2000, 2000, 2000, glm::dvec3(1.0)); }, "over the limit");
  for (double bad : {kNaN, -1.0, 2.0}) {
    phantom::RasterOptions ro;
    ro.noise_fraction = bad;
    expect_error([&] { make_scene(8, 8, 8, glm::dvec3(1.0), ro); }, "noise");
  }
}

class ViewValidation : public ::testing::Test {
 protected:
  void SetUp() override {
    renderer =
        std::make_unique<Renderer>(std::make_shared<const Volume>(small_volume()), one_substance());
    renderer->set_view(View::anterior(32, 32, 1.0));
    renderer->render();
    renderer->reset_stats();
  }
  // A refused view leaves the renderer as it was: the next frame runs nothing.
  void expect_view_refused(const View& v, const std::string& needle) {
    expect_error([&] { renderer->set_view(v); }, needle);
    renderer->render();
    EXPECT_EQ(renderer->stats()[Stage::Projection].runs, 0u);
    EXPECT_EQ(renderer->stats()[Stage::Compositing].runs, 0u);
    EXPECT_EQ(renderer->view().width, 32);
  }
  std::unique_ptr<Renderer> renderer;
};

TEST_F(ViewValidation, RefusesNonFiniteOrSingularTV) {
  View v = View::anterior(32, 32, 1.0);
  v.rotation[1][1] = kNaN;
  expect_view_refused(v, "non-finite");
  v = View::anterior(32, 32, 1.0);
  v.rotation[0] = glm::dvec3(0.0);
  expect_view_refused(v, "singular");
  v = View::anterior(32, 32, 1.0);
  v.rotation[0] = -v.rotation[0];
  expect_view_refused(v, "reflection");
  v = View::anterior(32, 32, 1.0);
  v.rotation = 2.0 * v.rotation;
  expect_view_refused(v, "not a rotation");
}

TEST_F(ViewValidation, RefusesBadPixelSize) {
  for (double bad : {0.0, -0.5, kNaN, kInf}) {
    expect_view_refused(View::anterior(32, 32, bad), "pixel size");
  }
}

TEST_F(ViewValidation, RefusesBadOutputSize) {
  expect_view_refused(View::anterior(0, 32, 1.0), "output size");
  expect_view_refused(View::anterior(32, 16385, 1.0), "output size");
}

TEST_F(ViewValidation, RefusesBadClipPolygons) {
  ClipPolygon p;
  p.vertices = {{0, 0, 0}, {1, 0, 0}};
  expect_error([&] { renderer->set_clip(p); }, "2 vertices");
  p.vertices.assign(9, glm::dvec3(0.0));
  expect_error([&] { renderer->set_clip(p); }, "9 vertices");
  p.vertices = {{0, 0, 0}, {1, 0, 0}, {1, kNaN, 0}};
  expect_error([&] { renderer->set_clip(p); }, "not finite");
  p.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5}};
  expect_error([&] { renderer->set_clip(p); }, "planar");
  p.vertices = {{0, 0, 0}, {2, 0, 0}, {0.5, 0.5, 0}, {2, 2, 0}, {0, 2, 0}};
  expect_error([&] { renderer->set_clip(p); }, "convex");
  renderer->render();
  EXPECT_EQ(renderer->stats()[Stage::Compositing].runs, 0u);
}

TEST_F(ViewValidation, DegenerateClipIsValidAndClipsNothing) {
  const Frame before = renderer->render();
  ClipPolygon p;
  p.vertices = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};  // collinear: zero area
  renderer->set_clip(p);
  const Frame& after = renderer->render();
  EXPECT_EQ(before.rgba, after.rgba);
}

}  // namespace
}  // namespace bsr::test
