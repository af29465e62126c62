#include "aruco_thread.hpp"

#include <chrono>

namespace bsr::gui {

ArucoThread::ArucoThread(const tracking::ArucoSourceConfig& config, vtk::TrackerBridge& bridge)
    : source_(std::make_unique<tracking::ArucoSource>(config)),
      bridge_(bridge),
      name_("ArUco " + source_->name()) {
  thread_ = std::thread([this] { run(); });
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
    const auto records = source_->next(t);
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

}  // namespace bsr::gui
