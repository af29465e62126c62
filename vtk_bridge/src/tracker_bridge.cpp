#include "bsr_vtk/tracker_bridge.hpp"

#include <chrono>
#include <cmath>

#include <vtkMatrix4x4.h>

#include "bsr/error.hpp"
#include "bsr_vtk/camera_sync.hpp"

namespace bsr::vtk {

double TrackerBridge::now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void TrackerBridge::publish(const std::string& prop, const tracking::Pose& pose,
                            const std::string& source, double captured_s) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const double now = now_s();  // under the lock, so a recording's times never go back
  if (recording_) recorded_.records.push_back({prop, pose});
  if (recording_) recorded_.records.back().pose.time_s = now - recording_start_s_;
  PropState& s = props_[prop];
  if (!source.empty()) s.source = source;
  if (pose.status == tracking::PoseStatus::Refused) {
    ++refused_;
    ++s.refused;
    return;
  }
  s.arrivals[s.arrival_count % s.arrivals.size()] = now;
  ++s.arrival_count;
  s.last_arrival_s = now;
  s.stale_reported = false;
  tracking::Pose p = pose;
  if (p.usable()) {
    s.last_raw = p;
    s.has_raw = true;
    if (const auto f = filters_.find(prop); f != filters_.end()) p = f->second.filter(p);
  } else if (const auto f = filters_.find(prop); f != filters_.end()) {
    f->second.reset();
  }
  if (p.usable()) {
    s.has_pending_usable = false;  // the pose below supersedes it
  } else if (s.has_pending && s.pending.usable()) {
    s.pending_usable = s.pending;
    s.has_pending_usable = true;
  }
  s.pending = p;
  s.has_pending = true;
  s.pending_captured_s = std::isfinite(captured_s) ? captured_s : now;
}

std::vector<TrackerBridge::Update> TrackerBridge::take() {
  const double now = now_s();
  struct Taken {
    std::string prop;
    tracking::Pose pose;
    glm::dmat4 calibration;
    bool calibrated;
  };
  std::vector<Taken> taken;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [prop, s] : props_) {
      const auto c = calibration_.find(prop);
      if (s.has_pending_usable) {
        s.has_pending_usable = false;
        taken.push_back({prop, s.pending_usable,
                         c != calibration_.end() ? c->second : glm::dmat4(1.0),
                         c != calibration_.end()});
      }
      if (s.has_pending) {
        s.has_pending = false;
        s.status = s.pending.status;
        s.latency_ms = 1e3 * (now - s.pending_captured_s);
        taken.push_back({prop, s.pending, c != calibration_.end() ? c->second : glm::dmat4(1.0),
                         c != calibration_.end()});
      } else if (!s.stale_reported && s.last_arrival_s >= 0.0 &&
                 now - s.last_arrival_s > stale_after_s_ &&
                 s.status != tracking::PoseStatus::Lost) {
        // Silence from a source: hold the prop where it is, and say so.
        s.stale_reported = true;
        s.status = tracking::PoseStatus::Stale;
        tracking::Pose stale;
        stale.status = tracking::PoseStatus::Stale;
        stale.time_s = s.last_raw.time_s;
        taken.push_back({prop, stale, glm::dmat4(1.0), false});
      }
    }
  }
  std::vector<Update> out;
  out.reserve(taken.size());
  for (const auto& t : taken) {
    Update u;
    u.prop = t.prop;
    u.status = t.pose.status;
    u.time_s = t.pose.time_s;
    if (t.pose.usable()) {
      glm::dmat4 m = t.pose.matrix();
      if (t.calibrated) m = m * t.calibration;
      const vtkSmartPointer<vtkMatrix4x4> vm = to_vtk_matrix(m);
      u.transform = vtkSmartPointer<vtkTransform>::New();
      u.transform->SetMatrix(vm);
    }
    out.push_back(std::move(u));
  }
  return out;
}

std::vector<TrackerBridge::PropStatus> TrackerBridge::status() const {
  const double now = now_s();
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<PropStatus> out;
  for (const auto& [prop, s] : props_) {
    PropStatus p;
    p.prop = prop;
    p.source = s.source;
    p.status = s.status;
    p.latency_ms = s.latency_ms;
    p.age_s = s.last_arrival_s >= 0.0 ? now - s.last_arrival_s : 0.0;
    p.calibrated = calibration_.count(prop) != 0;
    p.refused = s.refused;
    // Poses a second over the arrivals of the last second.
    const std::size_t n = std::min(s.arrival_count, s.arrivals.size());
    std::size_t recent = 0;
    double oldest = now;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = s.arrivals[i];
      if (now - t <= 1.0) {
        ++recent;
        oldest = std::min(oldest, t);
      }
    }
    if (recent >= 2 && now - oldest > 0.0) {
      p.rate_hz = static_cast<double>(recent - 1) / (s.last_arrival_s - oldest);
    }
    out.push_back(p);
  }
  return out;
}

void TrackerBridge::set_stale_after(double seconds) {
  if (!(std::isfinite(seconds) && seconds > 0.0)) {
    throw Error("stale timeout must be a positive number of seconds (got " +
                std::to_string(seconds) + ")");
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  stale_after_s_ = seconds;
}

double TrackerBridge::stale_after() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return stale_after_s_;
}

void TrackerBridge::set_calibration(const std::string& prop, const glm::dmat4& prop_to_marker) {
  std::string why;
  const tracking::Pose check = tracking::pose_from_matrix(prop_to_marker, 0.0, &why, 1e-6);
  if (!check.usable()) throw Error("calibration of '" + prop + "': " + why);
  const std::lock_guard<std::mutex> lock(mutex_);
  calibration_[prop] = check.matrix();
}

void TrackerBridge::clear_calibration(const std::string& prop) {
  const std::lock_guard<std::mutex> lock(mutex_);
  calibration_.erase(prop);
}

std::map<std::string, glm::dmat4> TrackerBridge::calibrations() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return calibration_;
}

glm::dmat4 TrackerBridge::calibrate_to_reference(const std::string& prop) {
  glm::dmat4 pose;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto s = props_.find(prop);
    if (s == props_.end() || !s->second.has_raw) {
      throw Error("cannot calibrate the " + prop + ": no pose from its tracker yet");
    }
    pose = s->second.last_raw.matrix();
    // Taken again at the next frame, so the prop lands on its reference at once.
    s->second.pending = s->second.last_raw;
    s->second.has_pending = true;
    s->second.pending_captured_s = now_s();
  }
  // The inverse of a rigid transform: [R t]^-1 = [R^T, -R^T t], exact where glm::inverse
  // would round.
  const glm::dmat3 rt = glm::transpose(glm::dmat3(pose));
  glm::dmat4 inv(rt);
  inv[3] = glm::dvec4(-(rt * glm::dvec3(pose[3])), 1.0);
  set_calibration(prop, inv);
  return inv;
}

void TrackerBridge::set_filter(const std::string& prop,
                               const tracking::OneEuroParameters& translation,
                               const tracking::OneEuroParameters& rotation) {
  const std::lock_guard<std::mutex> lock(mutex_);
  filters_.insert_or_assign(prop, tracking::OneEuroPoseFilter(translation, rotation));
}

void TrackerBridge::start_recording() {
  const std::lock_guard<std::mutex> lock(mutex_);
  recording_ = true;
  recording_start_s_ = now_s();
  recorded_.records.clear();
}

tracking::PoseLog TrackerBridge::stop_recording() {
  const std::lock_guard<std::mutex> lock(mutex_);
  recording_ = false;
  tracking::PoseLog out;
  out.records.swap(recorded_.records);
  return out;
}

bool TrackerBridge::recording() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return recording_;
}

std::size_t TrackerBridge::refused_count() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return refused_;
}

}  // namespace bsr::vtk
