#include "model/aruco_thread.hpp"

#include <chrono>

namespace bsr::app {

ArucoThread::ArucoThread(const tracking::ArucoSourceConfig& config, vtk::TrackerBridge& bridge)
    : source_(std::make_unique<tracking::ArucoSource>(config)),
      bridge_(bridge),
      name_("ArUco " + source_->name()) {
  thread_ = std::thread([this] { run(); });
}

std::string ArucoThread::error() const {
  const std::lock_guard<std::mutex> lock(error_mutex_);
  return error_;
}

ArucoThread::~ArucoThread() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void ArucoThread::run() {
  const double interval = source_->frame_interval_s();
  double next_frame = vtk::TrackerBridge::now_s();
  while (!stop_) {
    const double t = vtk::TrackerBridge::now_s();
    std::vector<tracking::PoseRecord> records;
    try {
      records = source_->next(t);
    } catch (const std::exception& e) {
      // Nothing may escape a thread; the props stop where they are and the panel says why.
      {
        const std::lock_guard<std::mutex> lock(error_mutex_);
        error_ = e.what();
      }
      for (const auto& target : source_->tracker().config().targets) {
        tracking::Pose lost;
        lost.status = tracking::PoseStatus::Lost;
        lost.time_s = t;
        bridge_.publish(target.prop, lost, name_, t);
      }
      ended_ = true;
      return;
    }
    for (const auto& r : records) bridge_.publish(r.prop, r.pose, name_, t);
    if (source_->ended()) {
      ended_ = true;  // every prop now holds, marked stale: nothing more will come
      return;
    }
    // A file at its own frame rate; a camera's read already waited for its frame.
    next_frame += interval;
    const double wait = next_frame - vtk::TrackerBridge::now_s();
    if (wait > 0.0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    } else {
      next_frame = vtk::TrackerBridge::now_s();
    }
  }
}

}  // namespace bsr::app
