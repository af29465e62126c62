// Image baselines for every method on the phantom and on the frog (BSR_SHARED_DATA_DIR), compared
// by SSIM with the named default threshold (tests/support/image_compare.hpp). A failing test saves
// its image in the build folder; BSR_UPDATE_BASELINES=1 rewrites the baselines after a reviewed
// change.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "bsr/renderer.hpp"
#include "bsr_io/scene_loader.hpp"
#include "bsr_phantom/phantom.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "support/image_compare.hpp"

namespace bsr::test {
namespace {

namespace fs = std::filesystem;

struct Scene {
  std::shared_ptr<const Volume> volume;
  std::vector<Substance> substances;
};

const Scene& phantom_scene() {
  static const Scene s = [] {
    const std::int64_t dims[3] = {110, 130, 120};
    phantom::Scene p = phantom::make_head_scene(dims, glm::dvec3(1.6));
    return Scene{p.volume, p.substances};
  }();
  return s;
}

const Scene* frog_scene() {
  static const std::optional<Scene> s = []() -> std::optional<Scene> {
    const fs::path seg = fs::path(BSR_SHARED_DATA_DIR) / "frog" / "frog.seg.nrrd";
    if (!fs::exists(seg)) return std::nullopt;
    io::SceneFiles files;
    files.labels = seg.string();
    io::LoadedScene l = io::load_scene(files);
    return Scene{l.volume, l.substances};
  }();
  return s ? &*s : nullptr;
}

constexpr int kSize = 256;

View view_of(const Volume& v, double azimuth, double elevation) {
  return View::anterior(kSize, kSize, 2.0 * v.bounding_radius_mm() / kSize)
      .orbited(azimuth, elevation);
}

std::optional<ClipPolygon> coronal_clip(const Volume& v) {
  const glm::dvec3 c = v.center_world() + glm::dvec3(0, 0.25 * v.spacing.y, 0);
  const double r = v.bounding_radius_mm();
  return ClipPolygon::from_plane_widget(c + glm::dvec3(-r, 0, -r), c + glm::dvec3(r, 0, -r),
                                        c + glm::dvec3(-r, 0, r));
}

// One frame of one method; "bsr" or a VtkMethod name.
Frame render(const Scene& s, const std::string& method, const View& view,
             const std::optional<ClipPolygon>& clip) {
  if (method == "bsr") {
    Renderer r(s.volume, s.substances);
    r.set_view(view);
    r.set_clip(clip);
    return r.render();
  }
  vtk::VtkViewOptions o;
  o.method = vtk::parse_vtk_method(method);
  vtk::VtkView v(s.volume, s.substances, o);
  v.set_view(view);
  v.set_clip(clip);
  return v.render_offscreen();
}

const char* const kMethods[] = {"bsr", "raycast-cpu", "raycast-gpu", "surface"};

class ImageBaselines : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "needs an X display (xvfb-run)";
  }
  void check(const Frame& f, const std::string& name) {
    const BaselineResult r = compare_with_baseline(f, name, fs::current_path().string());
    std::printf("%s\n", r.message.c_str());
    EXPECT_TRUE(r.passed) << r.message;
  }
};

TEST_F(ImageBaselines, PhantomEveryMethod) {
  const Scene& s = phantom_scene();
  for (const char* m : kMethods) {
    check(render(s, m, view_of(*s.volume, 30, 20), coronal_clip(*s.volume)),
          std::string("phantom_") + m);
  }
}

TEST_F(ImageBaselines, FrogEveryMethod) {
  const Scene* s = frog_scene();
  if (!s) GTEST_SKIP() << "no frog in " << BSR_SHARED_DATA_DIR;
  for (const char* m : kMethods) {
    check(render(*s, m, view_of(*s->volume, 30, 10), std::nullopt), std::string("frog_") + m);
  }
}

// The default threshold must catch a change the size of a one-degree turn of the camera.
TEST_F(ImageBaselines, OneDegreeTurnFailsTheDefault) {
  const Scene& s = phantom_scene();
  for (const char* m : kMethods) {
    const Frame a = render(s, m, view_of(*s.volume, 30, 20), coronal_clip(*s.volume));
    const Frame b = render(s, m, view_of(*s.volume, 31, 20), coronal_clip(*s.volume));
    const Frame again = render(s, m, view_of(*s.volume, 30, 20), coronal_clip(*s.volume));
    const double turned = ssim(a, b), same = ssim(a, again);
    std::printf("%s: SSIM after a 1 degree turn %.4f, re-rendered %.4f\n", m, turned, same);
    EXPECT_LT(turned, kDefaultSsimThreshold) << m;
    EXPECT_GE(same, kDefaultSsimThreshold) << m;
  }
}

}  // namespace
}  // namespace bsr::test
