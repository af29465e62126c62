#pragma once
#include <memory>
#include <string>
#include <vector>

#include "bsr_io/file_gate.hpp"
#include "bsr_tracking/aruco_tracker.hpp"
#include "bsr_tracking/one_euro_filter.hpp"

namespace cv {
class VideoCapture;
}

namespace bsr::tracking {

// Everything an ArUco source needs (the application reads it from a JSON file,
// app/src/aruco_config.hpp):
//   {"camera": 0,                      (a camera index)  or  "video": "props.avi",
//    "intrinsics": "camera.yml",       (OpenCV YAML; relative paths from this file's folder)
//    "dictionary": "DICT_4X4_50",
//    "props": [{"prop": "head", "id": 0, "length_mm": 60},
//              {"prop": "plane", "id": 4, "board": [2, 2], "length_mm": 30,
//               "separation_mm": 6}],
//    "filter": {"min_cutoff_hz": 1.0, "beta": 0.007},   (optional: the One Euro filter)
//    "stale_after_s": 0.5}
struct ArucoSourceConfig {
  int camera = -1;    // a camera index, or -1 for a video file
  std::string video;  // a video file (replayed at its own frame rate)
  std::string intrinsics;
  ArucoConfig aruco;
  OneEuroParameters filter;
  double stale_after_s = 0.5;
};

// A camera or a video file as a pose source. next() blocks until the next frame (a camera's
// pace; a file is read as fast as it is asked, its caller paces it by frame_interval_s()).
// At the end of a file, or when a camera stops, every prop holds its last pose marked Stale.
class ArucoSource {
 public:
  // Opens the camera or file and reads the intrinsics: throws bsr::Error naming what failed.
  explicit ArucoSource(const ArucoSourceConfig& config);
  ~ArucoSource();
  ArucoSource(const ArucoSource&) = delete;
  ArucoSource& operator=(const ArucoSource&) = delete;

  std::vector<PoseRecord> next(double now_s);
  bool ended() const { return ended_; }
  double frame_interval_s() const { return frame_interval_s_; }
  const std::string& name() const { return name_; }
  const ArucoTracker& tracker() const { return tracker_; }

 private:
  io::File video_;  // the video file, checked by the gate; OpenCV reads it through a link
  std::unique_ptr<io::LinkFolder> video_link_;
  std::unique_ptr<cv::VideoCapture> capture_;
  ArucoTracker tracker_;
  std::string name_;
  double frame_interval_s_ = 1.0 / 30.0;
  bool ended_ = false;
  std::vector<PoseRecord> last_;
};

}  // namespace bsr::tracking
