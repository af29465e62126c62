// Sessions, presets, ArUco configurations, pose logs and intrinsics are files from anywhere
// too: each refused with one short line naming it, at once, whatever it is.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "aruco_config.hpp"
#include "bsr/error.hpp"
#include "bsr_tracking/camera_intrinsics.hpp"
#include "bsr_tracking/pose_log.hpp"
#include "preset.hpp"
#include "recent_files.hpp"
#include "session.hpp"
#include "support/temp_dir_test.hpp"

namespace bsr::app {
namespace {

namespace fs = std::filesystem;

class HostileDocuments : public test::TempDirTest {
 protected:
  std::string fifo(const std::string& name) {
    const auto p = (dir / name).string();
    EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0);
    return p;
  }
  template <typename F>
  void refused(F&& read, const std::string& path, const std::string& needle) {
    std::string msg;
    try {
      read(path);
    } catch (const Error& e) {
      msg = e.what();
    } catch (const std::exception& e) {
      msg = std::string("not a bsr::Error: ") + e.what();
    }
    ASSERT_FALSE(msg.empty()) << path << " was read; expected a refusal mentioning " << needle;
    EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_LT(msg.size(), path.size() + 300) << msg;
  }
  // A valid session's text, to be spoiled one field at a time.
  std::string session_text() {
    Session s;
    s.scene.phantom = true;
    s.camera_position = {0, -500, 0};
    const std::string p = (dir / "good.json").string();
    save_session(s, p);
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), {}};
  }
};

const auto session = [](const std::string& p) { load_session(p); };
const auto preset = [](const std::string& p) { load_preset(p); };
const auto config = [](const std::string& p) { read_aruco_config(p); };
const auto pose_log = [](const std::string& p) { tracking::read_pose_log(p); };
const auto intrinsics = [](const std::string& p) { tracking::read_camera_intrinsics(p); };

TEST_F(HostileDocuments, FifosAndDevicesAreRefusedAtOnce) {
  const auto t0 = std::chrono::steady_clock::now();
  refused(session, fifo("s.json"), "a FIFO");
  refused(preset, fifo("p.json"), "a FIFO");
  refused(config, fifo("c.json"), "a FIFO");
  refused(pose_log, fifo("l.csv"), "a FIFO");
  refused(intrinsics, fifo("i.yml"), "a FIFO");
  fs::create_symlink("/dev/zero", dir / "zero.json");
  const std::string zero = (dir / "zero.json").string();
  refused(session, zero, "a character device");
  refused(preset, zero, "a character device");
  refused(config, zero, "a character device");
  refused(pose_log, zero, "a character device");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
}

// The recent files list is read at every start: whatever is at its path, the window opens,
// and the fault is one line naming the list (the controller shows it and starts empty).
TEST_F(HostileDocuments, RecentFilesListsAreRefusedByName) {
  const auto recent = [](const std::string& path) {
    RecentFiles r(path);
    try {
      r.load();
    } catch (...) {
      EXPECT_TRUE(r.entries().empty()) << path << ": a refused list keeps no entry";
      throw;
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  refused(recent, fifo("r.json"), "a FIFO");
  fs::create_symlink("/dev/zero", dir / "zero.json");
  refused(recent, (dir / "zero.json").string(), "a character device");
  refused(recent, write("cut.json", R"({"bsr_viewer_recent": 1, "recent": [{"labels": "a)"),
          "recent files list");
  refused(recent, write("other.json", R"({"bsr_viewer_session": 1})"),
          "not a bsr-viewer recent files list");
  refused(recent, write("v2.json", R"({"bsr_viewer_recent": 2, "recent": []})"), "version");
  refused(recent, write("list.json", R"({"bsr_viewer_recent": 1, "recent": {}})"),
          "recent is not a list");
  refused(recent, write("num.json", R"({"bsr_viewer_recent": 1, "recent": [{"labels": 7}]})"),
          "recent[0].labels is not a string");
  // A name kept as bytes (app/src/json_reader.hpp, file_name_json): hex, lower case, whole.
  refused(
      recent,
      write("hex.json", R"({"bsr_viewer_recent": 1, "recent": [{"labels": {"bytes": "2fzz"}}]})"),
      "'2fzz' is not lower-case hex");
  refused(
      recent,
      write("odd.json", R"({"bsr_viewer_recent": 1, "recent": [{"labels": {"bytes": "2f6"}}]})"),
      "an odd count of hex digits");
  refused(recent,
          write("obj.json", R"({"bsr_viewer_recent": 1, "recent": [{"labels": {"x": 1}}]})"),
          "recent[0].labels is not a file name");
  refused(recent, write("empty.json", R"({"bsr_viewer_recent": 1, "recent": [{"session": ""}]})"),
          "recent[0].session is empty");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  // A missing list is an empty one, not a fault.
  RecentFiles none((dir / "missing" / "recent.json").string());
  EXPECT_NO_THROW(none.load());
  EXPECT_TRUE(none.entries().empty());
}

TEST_F(HostileDocuments, DeepNestingIsRefusedWhileParsing) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  refused(session, write("deep.json", "{\"bsr_viewer_session\": " + deep + "}"), "nests deeper");
  refused(preset, write("deepp.json", "{\"bsr_viewer_preset\": " + deep + "}"), "nests deeper");
  refused(config, write("deepc.json", deep), "nests deeper");
}

TEST_F(HostileDocuments, VersionsAreCheckedInSixtyFourBitsAndQuotedShort) {
  refused(session, write("v.json", "{\"bsr_viewer_session\": 4294967297}"), "4294967297");
  refused(preset, write("vp.json", "{\"bsr_viewer_preset\": -4294967295}"), "-4294967295");
  refused(session,
          write("long.json", "{\"bsr_viewer_session\": \"" + std::string(1 << 20, 'x') + "\"}"),
          "...");
  refused(session, write("big.json", "{\"bsr_viewer_session\": 1e999}"), "not a valid session");
}

TEST_F(HostileDocuments, DegenerateCamerasAndPlanesAreRefusedByName) {
  std::string t = session_text();
  const std::string plane = t;
  auto replace = [](std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
  };
  // point1 on the origin: no rectangle.
  const auto o = t.find("\"origin\"");
  ASSERT_NE(o, std::string::npos);
  std::string flat = t;
  const auto p1 = flat.find("\"point1\"");
  const auto p1_end = flat.find(']', p1);
  const auto o_end = flat.find(']', o);
  flat.replace(p1, p1_end - p1, "\"point1\"" + flat.substr(o + 8, o_end - o - 8));
  refused(session, write("plane.json", flat), "degenerate plane");
  refused(session,
          write("cam.json", replace(t, "\"position\": [\n      0.0,\n      -500.0,",
                                    "\"position\": [\n      0.0,\n      0.0,")),
          "camera.position is its focal_point");
  // The slices' window/level, optional: a window that is no window, or not a number.
  const auto with_window = [&](const std::string& wl) {
    return replace(t, "\"views\":", "\"window_level\": " + wl + ",\n  \"views\":");
  };
  refused(session, write("wl0.json", with_window(R"({"window": 0, "level": 40})")),
          "window_level.window must be > 0");
  refused(session, write("wls.json", with_window(R"({"window": "wide", "level": 40})")),
          "window_level.window is not a number");
  refused(session, write("wll.json", with_window(R"({"window": 80})")), "has no");
  EXPECT_TRUE(
      load_session(write("wl.json", with_window(R"({"window": 80, "level": 40})"))).window_level ==
      (WindowLevel{80.0, 40.0}));
  // The layout and the crosshair, optional: a layout that is none, a crosshair not a point.
  const auto with = [&](const std::string& key, const std::string& value) {
    return replace(t, "\"views\":", "\"" + key + "\": " + value + ",\n  \"views\":");
  };
  refused(session, write("layout.json", with("layout", R"("three-up")")),
          "layout 'three-up' is not comparison or four-up");
  refused(session, write("layout2.json", with("layout", "2")), "layout");
  refused(session, write("cross.json", with("crosshair", "[1, 2]")),
          "session.crosshair is not three numbers");
  refused(session, write("cross2.json", with("crosshair", R"([1, "x", 3])")),
          "session.crosshair is not three finite numbers");
  refused(session, write("fill.json", with("slice_fill", "1.5")),
          "slice_fill is not within 0 .. 1");
  // How far the plane cuts, optional: a name that is none, or not a name; a session without
  // it (saved before it was chosen) cuts the whole plane.
  const std::string extent = R"("extent": "whole-plane")";
  ASSERT_NE(t.find(extent), std::string::npos);
  refused(session, write("extent.json", replace(t, extent, R"("extent": "half")")),
          "plane.extent 'half' is not whole-plane or polygon");
  refused(session, write("extent2.json", replace(t, extent, R"("extent": 1)")), "extent");
  EXPECT_TRUE(load_session(write("extent3.json", replace(t, extent, R"("extent": "polygon")")))
                  .cut_extent == ClipExtent::Polygon);
  EXPECT_TRUE(load_session(write("extent4.json", replace(t, extent + ",", ""))).cut_extent ==
              ClipExtent::WholePlane);
}

TEST_F(HostileDocuments, ArucoBoardsCannotOverflow) {
  refused(config,
          write("board.json",
                R"({"video": "v.avi", "intrinsics": "i.yml", "props": [{"prop": "head", "id": 0,
                   "length_mm": 30, "board": [65536, 65536], "separation_mm": 5}]})"),
          "each 1..1024");
}

TEST_F(HostileDocuments, PoseLogLinesAreBoundedAndNotEchoed) {
  const std::string header = "time_s,prop,tx,ty,tz,qw,qx,qy,qz,status\n";
  refused(pose_log, write("long.csv", header + std::string(1 << 20, '7') + "\n"),
          "line 2 is longer than 4096 bytes");
  refused(pose_log,
          write("bad.csv", header + "1,head,0,0,0,1,0,0,0," + std::string(3000, 's') + "\n"),
          "unknown status");
  const auto log = tracking::read_pose_log(
      write("ok.csv", header + "0.5,head,1,2,3,1,0,0,0,valid\r\n1.0,wand,0,0,0,1,0,0,0,lost\n"));
  ASSERT_EQ(log.records.size(), 2u);
  EXPECT_EQ(log.records[0].prop, "head");
  EXPECT_DOUBLE_EQ(log.records[0].pose.translation.z, 3.0);
}

TEST_F(HostileDocuments, IntrinsicsAreParsedFromTheCheckedBytes) {
  refused(intrinsics, write("bad.yml", "%YAML:1.0\ncamera_matrix: [[[["), "i");
  const std::string ok =
      write("ok.yml",
            "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
            "   dt: d\n   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n");
  const auto k = tracking::read_camera_intrinsics(ok);
  EXPECT_DOUBLE_EQ(k.fx, 500.0);
  EXPECT_DOUBLE_EQ(k.cy, 240.0);
}

}  // namespace
}  // namespace bsr::app
