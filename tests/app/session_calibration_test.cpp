// Tracked props' calibrations in a session: saved, read back exactly, and a transform that is
// not rigid refused by name.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <glm/gtc/quaternion.hpp>

#include "atomic_file.hpp"
#include "bsr/error.hpp"
#include "session.hpp"

namespace bsr::app {
namespace {

TEST(SessionCalibration, RoundTripsAndRefusesANonRigidOne) {
  const auto dir = std::filesystem::temp_directory_path() / "bsr_session_calibration";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "s.json").string();
  Session s;
  s.scene.phantom = true;
  s.camera_position = {0.0, -500.0, 0.0};  // a camera that looks somewhere
  glm::dmat4 m(glm::mat3_cast(glm::angleAxis(0.3, glm::normalize(glm::dvec3(1, 2, 3)))));
  m[3] = glm::dvec4(4.0, -5.0, 6.0, 1.0);
  s.calibrations["wand"] = m;
  save_session(s, path);
  const Session back = load_session(path);
  ASSERT_EQ(back.calibrations.count("wand"), 1u);
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) EXPECT_EQ(back.calibrations.at("wand")[c][r], m[c][r]);
  }
  // Sheared: the first row's second entry changed by 0.3.
  glm::dmat4 sheared = m;
  sheared[1][0] += 0.3;
  s.calibrations["wand"] = sheared;
  save_session(s, path);
  try {
    load_session(path);
    ADD_FAILURE() << "a sheared calibration was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tracking.calibration.'wand' is not a rigid transform"),
              std::string::npos)
        << e.what();
  }
  // A session written before calibrations existed still loads.
  std::string text = read_file(path, "session");
  const auto at = text.find(",\n  \"tracking\"");
  ASSERT_NE(at, std::string::npos);
  const auto end = text.find("\n  }", at + 1);
  text.erase(at, end + 4 - at);
  write_file_atomically(path, text);
  EXPECT_TRUE(load_session(path).calibrations.empty());
}

}  // namespace
}  // namespace bsr::app
