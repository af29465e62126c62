#pragma once
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>
#include <vtkTransform.h>

#include "bsr_tracking/pose.hpp"

namespace bsr::vtk {

// The hand-off from tracker threads to the render thread: sources publish poses whenever they
// have them; the render thread takes, once per frame, a vtkTransform for every prop that
// changed since the last frame (the newest pose wins; older ones in between are not applied).
// A prop's calibration (prop to tracked marker or device, set in the session) is applied on
// the way: transform = pose * calibration.
class TrackerBridge {
 public:
  struct Update {
    std::string prop;
    vtkSmartPointer<vtkTransform> transform;  // null unless status is usable
    tracking::PoseStatus status = tracking::PoseStatus::Lost;
    double time_s = 0.0;
  };

  // Any thread. A refused pose is counted and dropped (never applied); stale and lost ones
  // are passed on as a status change without a transform.
  void publish(const std::string& prop, const tracking::Pose& pose);
  // Render thread, once per frame.
  std::vector<Update> take();
  // Throws bsr::Error for a calibration that is not a rigid transform (it would be applied
  // to every pose of the prop).
  void set_calibration(const std::string& prop, const glm::dmat4& prop_to_marker);
  std::size_t refused_count() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, tracking::Pose> pending_;
  std::map<std::string, glm::dmat4> calibration_;
  std::size_t refused_ = 0;
};

}  // namespace bsr::vtk
