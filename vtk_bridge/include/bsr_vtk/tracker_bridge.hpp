#pragma once
#include <array>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>
#include <vtkTransform.h>

#include "bsr_tracking/one_euro_filter.hpp"
#include "bsr_tracking/pose.hpp"
#include "bsr_tracking/pose_log.hpp"

namespace bsr::vtk {

// The hand-off from tracker threads to the render thread: sources publish poses whenever they
// have them; the render thread takes, once per frame, a vtkTransform for every prop that
// changed since the last frame (the newest pose wins; older ones in between are not applied).
// On the way a prop's pose is filtered (its One Euro filter, if it has one) and its
// calibration applied: transform = pose * calibration, calibration = prop to tracked marker
// or device, as the session stores it.
class TrackerBridge {
 public:
  struct Update {
    std::string prop;
    vtkSmartPointer<vtkTransform> transform;  // null unless status is usable
    tracking::PoseStatus status = tracking::PoseStatus::Lost;
    double time_s = 0.0;
  };

  // What the status panel shows for one prop.
  struct PropStatus {
    std::string prop;
    std::string source;  // who published its last pose
    tracking::PoseStatus status = tracking::PoseStatus::Lost;
    double rate_hz = 0.0;     // poses a second, over the last second
    double latency_ms = 0.0;  // capture (or publication) to the frame that took it, last pose
    double age_s = 0.0;       // since its last pose
    bool calibrated = false;
    std::size_t refused = 0;
  };

  // Seconds on the monotonic clock the bridge counts in (std::chrono::steady_clock).
  static double now_s();

  // Any thread. A refused pose is counted and dropped (never applied); stale and lost ones
  // are passed on as a status change without a transform. `captured_s` is when the source
  // measured it, on now_s()'s clock (NaN: when it was published).
  void publish(const std::string& prop, const tracking::Pose& pose, const std::string& source = "",
               double captured_s = std::numeric_limits<double>::quiet_NaN());
  // Render thread, once per frame. A prop with no pose for stale_after_s() is reported Stale
  // once (its model stops where it is) until a pose arrives again.
  std::vector<Update> take();

  std::vector<PropStatus> status() const;
  void set_stale_after(double seconds);  // throws bsr::Error unless positive and finite
  double stale_after() const;

  // Throws bsr::Error for a calibration that is not a rigid transform (it would be applied
  // to every pose of the prop).
  void set_calibration(const std::string& prop, const glm::dmat4& prop_to_marker);
  void clear_calibration(const std::string& prop);
  std::map<std::string, glm::dmat4> calibrations() const;
  // The GUI's calibration step: the prop is held in its reference pose, so its latest pose
  // becomes that reference (the identity placement): calibration = pose^-1. Returns it;
  // throws bsr::Error naming the prop when it has no usable pose to calibrate from.
  glm::dmat4 calibrate_to_reference(const std::string& prop);

  // Filters every pose of `prop` from now on (poses from its source's clock; reset when
  // the prop is lost, so a reappearing prop does not glide in from where it vanished).
  void set_filter(const std::string& prop, const tracking::OneEuroParameters& translation,
                  const tracking::OneEuroParameters& rotation);

  // Recording: every pose published from now on, as it arrived (before filtering), timed
  // on the bridge's clock from the start, in the pose log format.
  void start_recording();
  tracking::PoseLog stop_recording();
  bool recording() const;

  std::size_t refused_count() const;

 private:
  struct PropState {
    tracking::Pose pending;
    bool has_pending = false;
    // A usable pose that a status change (stale, lost) followed before any frame took it:
    // handed over first, so the prop stops where it was last measured, not short of it.
    tracking::Pose pending_usable;
    bool has_pending_usable = false;
    tracking::Pose last_raw;  // the last usable pose as measured, for calibration
    bool has_raw = false;
    std::string source;
    tracking::PoseStatus status = tracking::PoseStatus::Lost;
    double last_arrival_s = -1.0;
    double pending_captured_s = 0.0;
    double latency_ms = 0.0;
    std::array<double, 64> arrivals{};  // a ring of arrival times, for the rate
    std::size_t arrival_count = 0;
    bool stale_reported = false;
    std::size_t refused = 0;
  };

  mutable std::mutex mutex_;
  std::map<std::string, PropState> props_;
  std::map<std::string, glm::dmat4> calibration_;
  std::map<std::string, tracking::OneEuroPoseFilter> filters_;
  double stale_after_s_ = 0.5;
  std::size_t refused_ = 0;
  bool recording_ = false;
  double recording_start_s_ = 0.0;
  tracking::PoseLog recorded_;
};

}  // namespace bsr::vtk
