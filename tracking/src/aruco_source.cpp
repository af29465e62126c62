#include "bsr_tracking/aruco_source.hpp"

#include <cmath>
#include <filesystem>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>

#include "bsr/error.hpp"

namespace bsr::tracking {

namespace {

ArucoTracker make_tracker(const ArucoSourceConfig& config) {
  if (config.intrinsics.empty()) throw Error("ArUco: no camera intrinsics file given");
  return ArucoTracker(config.aruco, read_camera_intrinsics(config.intrinsics));
}

}  // namespace

ArucoSource::ArucoSource(const ArucoSourceConfig& config)
    : capture_(std::make_unique<cv::VideoCapture>()), tracker_(make_tracker(config)) {
  if (!(config.stale_after_s > 0.0)) throw Error("ArUco: stale_after_s must be positive");
  bool opened = false;
  // OpenCV tries every video backend in turn and logs each one's complaint; the user gets
  // one line from us instead.
  const auto level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  try {
    if (config.camera >= 0) {
      name_ = "camera " + std::to_string(config.camera);
      opened = capture_->open(config.camera);
    } else {
      if (config.video.empty()) throw Error("ArUco: neither a camera nor a video file given");
      name_ = config.video;
      // A FIFO, a device or a folder is refused before OpenCV sees it (it would wait on a
      // FIFO forever), and OpenCV opens exactly the file checked.
      video_ = io::File::open(config.video, "video");
      // OpenCV picks its backend by the extension: the link keeps the name's.
      video_link_ = std::make_unique<io::LinkFolder>();
      const std::string ext = std::filesystem::path(config.video).extension().string();
      opened = capture_->open(video_link_->add("video" + ext.substr(0, 16), video_));
    }
  } catch (const cv::Exception& e) {
    cv::utils::logging::setLogLevel(level);
    throw Error(name_ + ": cannot open (" + e.err + ")");
  } catch (...) {
    cv::utils::logging::setLogLevel(level);
    throw;
  }
  cv::utils::logging::setLogLevel(level);
  if (!opened) throw Error(name_ + ": cannot open as a camera or video");
  const double fps = capture_->get(cv::CAP_PROP_FPS);
  if (std::isfinite(fps) && fps > 0.0 && fps < 1000.0) frame_interval_s_ = 1.0 / fps;
}

ArucoSource::~ArucoSource() = default;

std::vector<PoseRecord> ArucoSource::next(double now_s) {
  cv::Mat frame;
  if (!ended_) {
    try {
      if (!capture_->read(frame) || frame.empty()) ended_ = true;
    } catch (const cv::Exception&) {
      ended_ = true;  // a camera unplugged or a file cut short: the same as its end
    }
  }
  if (ended_) {
    // Hold, do not move: the last pose of every prop, marked stale.
    std::vector<PoseRecord> held = last_;
    if (held.empty()) {
      for (const auto& t : tracker_.config().targets) held.push_back({t.prop, Pose{}});
    }
    for (auto& r : held) {
      r.pose.status = PoseStatus::Stale;
      r.pose.time_s = now_s;
    }
    return held;
  }
  auto records = tracker_.track(frame, now_s);
  for (const auto& r : records) {
    if (!r.pose.usable()) continue;
    bool found = false;
    for (auto& l : last_) {
      if (l.prop == r.prop) {
        l.pose = r.pose;
        found = true;
      }
    }
    if (!found) last_.push_back(r);
  }
  return records;
}

}  // namespace bsr::tracking
