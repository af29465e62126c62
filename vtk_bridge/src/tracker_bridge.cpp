#include "bsr_vtk/tracker_bridge.hpp"

#include <vtkMatrix4x4.h>

#include "bsr/error.hpp"

namespace bsr::vtk {

void TrackerBridge::publish(const std::string& prop, const tracking::Pose& pose) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (pose.status == tracking::PoseStatus::Refused) {
    ++refused_;
    return;
  }
  pending_[prop] = pose;
}

std::vector<TrackerBridge::Update> TrackerBridge::take() {
  std::map<std::string, tracking::Pose> poses;
  std::map<std::string, glm::dmat4> calibration;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    poses.swap(pending_);
    calibration = calibration_;
  }
  std::vector<Update> out;
  out.reserve(poses.size());
  for (const auto& [prop, pose] : poses) {
    Update u;
    u.prop = prop;
    u.status = pose.status;
    u.time_s = pose.time_s;
    if (pose.usable()) {
      glm::dmat4 m = pose.matrix();
      if (const auto c = calibration.find(prop); c != calibration.end()) m = m * c->second;
      auto vm = vtkSmartPointer<vtkMatrix4x4>::New();
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) vm->SetElement(r, c, m[c][r]);
      }
      u.transform = vtkSmartPointer<vtkTransform>::New();
      u.transform->SetMatrix(vm);
    }
    out.push_back(std::move(u));
  }
  return out;
}

void TrackerBridge::set_calibration(const std::string& prop, const glm::dmat4& prop_to_marker) {
  std::string why;
  const tracking::Pose check = tracking::pose_from_matrix(prop_to_marker, 0.0, &why, 1e-6);
  if (!check.usable()) throw Error("calibration of '" + prop + "': " + why);
  const std::lock_guard<std::mutex> lock(mutex_);
  calibration_[prop] = check.matrix();
}

std::size_t TrackerBridge::refused_count() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return refused_;
}

}  // namespace bsr::vtk
