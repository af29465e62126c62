// The ArUco configuration file: the shipped example reads, and each mistake is named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "aruco_config.hpp"
#include "bsr/error.hpp"

namespace bsr::app {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "bsr_aruco_config";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& text) {
  const std::string path = write("bad.json", text);
  try {
    read_aruco_config(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ArucoConfig, ShippedExampleReads) {
  const auto c = read_aruco_config(std::string(BSR_RESOURCE_DIR) + "/tracking/aruco_example.json");
  EXPECT_EQ(c.camera, 0);
  EXPECT_TRUE(c.video.empty());
  // Relative to the file: the example's intrinsics sit beside it.
  EXPECT_TRUE(std::filesystem::exists(c.intrinsics)) << c.intrinsics;
  ASSERT_EQ(c.aruco.targets.size(), 3u);
  EXPECT_EQ(c.aruco.targets[1].prop, "plane");
  EXPECT_EQ(c.aruco.targets[1].markers_x, 2);
  EXPECT_EQ(c.aruco.targets[1].separation_mm, 6.0);
  EXPECT_EQ(c.stale_after_s, 0.5);
}

TEST(ArucoConfig, MistakesAreNamed) {
  const std::string props = R"("props": [{"prop": "head", "id": 0, "length_mm": 60}])";
  EXPECT_NE(error_of("{").find("not a valid ArUco configuration"), std::string::npos);
  EXPECT_NE(error_of(R"({"intrinsics": "c.yml", )" + props + "}").find("exactly one of"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"camera": 0, "video": "v.avi", "intrinsics": "c.yml", )" + props + "}")
                .find("exactly one of"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"camera": 1.5, "intrinsics": "c.yml", )" + props + "}")
                .find("camera must be a whole number"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"camera": 0, )" + props + "}").find("no 'intrinsics'"), std::string::npos);
  EXPECT_NE(error_of(R"({"camera": 0, "intrinsics": "c.yml", "props": []})").find("non-empty"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"camera": 0, "intrinsics": "c.yml",
                         "props": [{"prop": "head", "id": 0}]})")
                .find("props[0] has no 'length_mm'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"camera": 0, "intrinsics": "c.yml", "props": [{"prop": "head",
                         "id": 0, "length_mm": 30, "board": [2]}]})")
                .find("board must be"),
            std::string::npos);
  EXPECT_NE(
      error_of(R"({"camera": 0, "intrinsics": "c.yml", )" + props + R"(, "stale_after_s": 0})")
          .find("stale_after_s must be > 0"),
      std::string::npos);
  EXPECT_NE(error_of("{}").find("bad.json"), std::string::npos);  // the file is named
}

}  // namespace
}  // namespace bsr::app
