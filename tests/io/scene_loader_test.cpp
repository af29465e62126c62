// From files to a renderable scene: label-only, paired, intensity-only by threshold, and world
// orientation kept end to end (a marker on the patient's left is drawn on the screen's right
// in an anterior view, whatever the file's space and axis order).
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "bsr/error.hpp"
#include "bsr/renderer.hpp"
#include "bsr_io/orientation.hpp"
#include "bsr_io/scene_loader.hpp"
#include "io_test_support.hpp"

namespace bsr::test {
namespace {

namespace fs = std::filesystem;

// An ASCII NRRD of n^3 voxels; value(i, j, k) gives each voxel.
template <typename F>
std::string nrrd_text(int n, const std::string& type, const std::string& space,
                      const std::string& directions, F&& value) {
  std::ostringstream os;
  os << "NRRD0004\ntype: " << type << "\ndimension: 3\nspace: " << space << "\nsizes: " << n << " "
     << n << " " << n << "\nspace directions: " << directions
     << "\nspace origin: (10,-20,30)\nencoding: ascii\n\n";
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) os << value(i, j, k) << "\n";
    }
  }
  return os.str();
}

class Scenes : public BadFiles {};

TEST_F(Scenes, FrogLabelsBecomeNamedSubstances) {
  const fs::path seg = kData / "frog" / "frog.seg.nrrd";
  if (!fs::exists(seg)) GTEST_SKIP() << "no " << seg;
  io::SceneFiles files;
  files.labels = seg.string();
  const auto scene = io::load_scene(files);
  ASSERT_GE(scene.substances.size(), 15u);
  EXPECT_EQ(scene.substances[0].name, "blood");
  EXPECT_EQ(scene.substances[0].label, 1);
  EXPECT_FALSE(scene.volume->has_intensity());
}

TEST_F(Scenes, PairedFilesOnOneGridAndRefusedOnTwo) {
  const std::string dirs = "(1,0,0) (0,1,0) (0,0,2)";
  io::SceneFiles files;
  files.labels = write(
      "l.nrrd", nrrd_text(6, "uchar", "LPS", dirs, [](int i, int, int) { return i < 3 ? 1 : 2; }));
  files.intensity = write("i.nrrd", nrrd_text(6, "short", "LPS", dirs, [](int i, int j, int k) {
                            return i + 10 * j + 100 * k;
                          }));
  const auto scene = io::load_scene(files);
  EXPECT_EQ(scene.substances.size(), 2u);
  EXPECT_EQ(scene.volume->intensity[5 + 6 * 2], 25.0f);
  files.intensity = write("other.nrrd", nrrd_text(6, "short", "LPS", "(1,0,0) (0,1,0) (0,0,2.5)",
                                                  [](int, int, int) { return 0; }));
  try {
    io::load_scene(files);
    ADD_FAILURE() << "grids that disagree were paired";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("l.nrrd"), std::string::npos) << msg;
    EXPECT_NE(msg.find("other.nrrd"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not on the same grid"), std::string::npos) << msg;
  }
}

TEST_F(Scenes, IntensityOnlyByOtsuOrGivenThresholds) {
  // A bright ball (300) in a dim box (50): Otsu separates them, so the ball is one substance.
  io::SceneFiles files;
  auto ball = [](int i, int j, int k) {
    return (i - 6) * (i - 6) + (j - 6) * (j - 6) + (k - 6) * (k - 6) < 16 ? 300 : 50;
  };
  std::uint64_t in_ball = 0;
  for (int k = 0; k < 12; ++k) {
    for (int j = 0; j < 12; ++j) {
      for (int i = 0; i < 12; ++i) in_ball += ball(i, j, k) == 300 ? 1 : 0;
    }
  }
  files.intensity =
      write("ball.nrrd", nrrd_text(12, "short", "LPS", "(1,0,0) (0,1,0) (0,0,1)", ball));
  const auto otsu = io::load_scene(files);
  ASSERT_EQ(otsu.thresholds.size(), 1u);
  EXPECT_GT(otsu.thresholds[0], 50.0);
  EXPECT_LE(otsu.thresholds[0], 300.0);
  ASSERT_EQ(otsu.substances.size(), 1u);
  EXPECT_EQ(otsu.segments[0].voxels, in_ball);
  EXPECT_TRUE(otsu.volume->has_intensity());

  files.thresholds = {10.0, 100.0};
  const auto two = io::load_scene(files);
  ASSERT_EQ(two.substances.size(), 2u);
  EXPECT_EQ(two.substances[0].name, "intensity 10 .. 100");
  EXPECT_EQ(two.substances[1].name, "intensity >= 100");
  EXPECT_EQ(two.segments[0].voxels + two.segments[1].voxels, 12u * 12u * 12u);

  files.labels = files.intensity;
  EXPECT_THROW(io::load_scene(files), Error);  // thresholds with a label map: refused
  EXPECT_THROW(io::load_scene(io::SceneFiles{}), Error);
}

// Where a marker's pixels lie in an anterior BSR view, relative to the screen centre.
glm::dvec2 marker_offset(const io::LoadedScene& scene) {
  Renderer r(scene.volume, scene.substances);
  r.set_view(View::anterior(64, 64, 0.5));
  const Frame& f = r.render();
  glm::dvec2 sum(0.0);
  int n = 0;
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      if (f.substance[y * f.width + x] == 0) {
        sum += glm::dvec2(x + 0.5, y + 0.5);
        ++n;
      }
    }
  }
  EXPECT_GT(n, 0);
  return sum / static_cast<double>(std::max(n, 1)) - glm::dvec2(32.0);
}

TEST_F(Scenes, PatientLeftIsScreenRightInEverySpaceAndAxisOrder) {
  // A marker block near one face of a 16^3 grid, and a body block at the centre that fixes
  // the grid's centre as the view's; the file puts the marker at patient left and superior.
  struct Case {
    const char* name;
    const char* space;
    const char* directions;
    int marker_axis_left;  // index axis (0 i, 1 j, 2 k) that runs toward patient left
    bool left_at_high;     // whether patient left is at the high end of that axis
    int marker_axis_up;    // index axis that runs toward superior
  };
  const Case cases[] = {
      {"lps.nrrd", "LPS", "(1,0,0) (0,1,0) (0,0,1)", 0, true, 2},
      // RAS identity, as NIfTI tools store images: +i is patient right.
      {"ras.nrrd", "RAS", "(1,0,0) (0,1,0) (0,0,1)", 0, false, 2},
      // Axes permuted and the slices stacked anterior-to-posterior: i->A, j->L, k->S.
      {"perm.nrrd", "LPS", "(0,-1,0) (1,0,0) (0,0,1)", 1, true, 2},
      // Sagittal slices: i->P, j->I, k->L.
      {"sag.nrrd", "LPS", "(0,1,0) (0,0,-1) (1,0,0)", 2, true, 1},
  };
  for (const Case& c : cases) {
    auto value = [&](int i, int j, int k) {
      const int ijk[3] = {i, j, k};
      const int left = c.left_at_high ? ijk[c.marker_axis_left] : 15 - ijk[c.marker_axis_left];
      // Superior is the high end of the up axis unless its direction points inferior (sag).
      const bool up_high = std::string(c.name) != "sag.nrrd";
      const int up = up_high ? ijk[c.marker_axis_up] : 15 - ijk[c.marker_axis_up];
      if (left >= 13 && up >= 13) return 1;  // the marker: left and superior
      return 0;
    };
    io::SceneFiles files;
    files.labels = write(c.name, nrrd_text(16, "uchar", c.space, c.directions, value));
    const auto scene = io::load_scene(files);
    const glm::dvec2 off = marker_offset(scene);
    EXPECT_GT(off.x, 3.0) << c.name << ": the patient's left is not on the screen's right";
    EXPECT_LT(off.y, -3.0) << c.name << ": superior is not up";
  }
}

TEST(Orientation, LettersAndObliquity) {
  EXPECT_EQ(io::axis_letters(glm::dmat3(1.0)), "LPS");
  EXPECT_EQ(
      io::axis_letters(glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1))),
      "RAS");
  EXPECT_EQ(
      io::axis_letters(glm::dmat3(glm::dvec3(0, 0, -1), glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0))),
      "ILP");
  EXPECT_NEAR(io::obliquity_deg(glm::dmat3(1.0)), 0.0, 1e-9);
  const double c = std::cos(0.3), s = std::sin(0.3);
  const glm::dmat3 tilted(glm::dvec3(c, s, 0), glm::dvec3(-s, c, 0), glm::dvec3(0, 0, 1));
  EXPECT_NEAR(io::obliquity_deg(tilted), 0.3 * 180.0 / 3.14159265358979, 1e-9);
}

}  // namespace
}  // namespace bsr::test
