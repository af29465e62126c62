#pragma once
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "bsr_tracking/aruco_source.hpp"
#include "bsr_vtk/tracker_bridge.hpp"

namespace bsr::app {

// An ArUco camera or video read on a thread of its own (a camera's read blocks until its
// next frame), publishing every prop's pose to the bridge; a video file is paced at its own
// frame rate. Latency is counted from the frame's request.
class ArucoThread {
 public:
  // Opens the source: throws bsr::Error naming what could not be opened.
  ArucoThread(const tracking::ArucoSourceConfig& config, vtk::TrackerBridge& bridge);
  ~ArucoThread();
  ArucoThread(const ArucoThread&) = delete;
  ArucoThread& operator=(const ArucoThread&) = delete;

  const std::string& name() const { return name_; }
  bool ended() const { return ended_; }
  // Why the source stopped, when an error stopped it; empty otherwise.
  std::string error() const;

 private:
  void run();

  std::unique_ptr<tracking::ArucoSource> source_;
  vtk::TrackerBridge& bridge_;
  std::string name_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> ended_{false};
  mutable std::mutex error_mutex_;
  std::string error_;
  std::thread thread_;
};

}  // namespace bsr::app
