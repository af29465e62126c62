#include "model/tracking_controller.hpp"

#include <vtkMatrix4x4.h>
#include <vtkTransform.h>

#include <cstdio>
#include <filesystem>

#include "aruco_config.hpp"
#include "atomic_file.hpp"
#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"
#include "bsr_vtk/camera_sync.hpp"
#include "model/aruco_thread.hpp"

namespace bsr::app {

const char* to_string(PropId prop) {
  switch (prop) {
    case PropId::Head:
      return "head";
    case PropId::Plane:
      return "plane";
    case PropId::Wand:
      return "wand";
  }
  return "?";
}

std::optional<PropId> parse_prop_id(const std::string& name) {
  for (auto p : {PropId::Head, PropId::Plane, PropId::Wand}) {
    if (name == to_string(p)) return p;
  }
  return std::nullopt;
}

TrackingController::TrackingController(SceneModel& model) : model_(model) {}

TrackingController::~TrackingController() {
  aruco_.reset();  // its thread publishes into bridge_: stop it first
  if (record_path_.empty()) return;
  try {
    stop_recording();
  } catch (const std::exception& e) {
    // A destructor must not throw; the user still has to hear that the log is not there.
    std::fprintf(stderr, "bsr-viewer: %s\n", e.what());
  }
}

void TrackingController::start_replay(const std::string& log_path) {
  start_replay(tracking::read_pose_log(log_path),
               "replay " + std::filesystem::path(log_path).filename().string());
}

void TrackingController::start_replay(tracking::PoseLog log, std::string name) {
  replay_ = std::make_unique<tracking::PoseReplay>(std::move(log));
  replay_name_ = std::move(name);
  replay_->start(vtk::TrackerBridge::now_s());
  sources_changed_ = true;
}

bool TrackingController::replay_finished() const { return !replay_ || replay_->finished(); }

void TrackingController::start_spacemouse() {
  if (!spacemouse_) {
    spacemouse_ = std::make_unique<tracking::SpaceMouseSource>(tracking::make_hidapi_backend());
  }
  sources_changed_ = true;
}

void TrackingController::start_aruco(const std::string& config_path) {
  const tracking::ArucoSourceConfig config = read_aruco_config(config_path);
  aruco_.reset();  // one camera at a time: the old thread stops before the new one opens
  bridge_.set_stale_after(config.stale_after_s);
  for (const auto& t : config.aruco.targets) {
    bridge_.set_filter(t.prop, config.filter, tracking::OneEuroParameters{1.0, 0.02, 1.0});
  }
  // The camera, intrinsics and video are opened here; their faults name the configuration.
  aruco_ =
      io::guard_file(config_path, [&] { return std::make_unique<ArucoThread>(config, bridge_); });
  sources_changed_ = true;
}

void TrackingController::start_recording(const std::string& path) {
  const auto folder = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(folder)) {
    throw Error(path + ": cannot record there (no folder " + folder.string() + ")");
  }
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw Error(path + ": cannot record there (it is a folder or another non-regular file)");
  }
  record_path_ = path;
  bridge_.start_recording();
  sources_changed_ = true;
}

std::size_t TrackingController::stop_recording() {
  if (record_path_.empty()) return 0;
  const tracking::PoseLog log = bridge_.stop_recording();
  const std::string path = record_path_;
  record_path_.clear();
  sources_changed_ = true;
  write_file_atomically(path, tracking::format_pose_log(log));
  return log.records.size();
}

void TrackingController::calibrate(PropId prop) {
  bridge_.calibrate_to_reference(to_string(prop));
  apply();
}

void TrackingController::replace_calibrations(
    const std::map<std::string, glm::dmat4>& calibrations) {
  for (const auto& [prop, m] : bridge_.calibrations()) bridge_.clear_calibration(prop);
  for (const auto& [prop, m] : calibrations) bridge_.set_calibration(prop, m);
}

std::size_t TrackingController::tick(double now_s) {
  if (replay_ && !replay_->finished()) {
    for (const auto& r : replay_->poll(now_s)) bridge_.publish(r.prop, r.pose, replay_name_);
  }
  if (spacemouse_) {
    const tracking::Pose p = spacemouse_->poll(now_s);
    if (spacemouse_->connected()) bridge_.publish(spacemouse_->prop(), p, "SpaceMouse", now_s);
  }
  return apply();
}

std::size_t TrackingController::apply() {
  const auto updates = bridge_.take();
  if (updates.empty()) return 0;
  const glm::dvec3 c = model_.volume().center_world();
  std::size_t applied = 0;
  for (const auto& u : updates) {
    if (!u.transform) continue;  // stale or lost: the prop holds still
    const std::optional<PropId> prop = parse_prop_id(u.prop);
    if (!prop) continue;  // a log's or a configuration's prop this scene does not have
    const glm::dmat4 m = vtk::to_glm(u.transform->GetMatrix());
    switch (*prop) {
      case PropId::Head: {
        // The head turning by R is the camera turning by R^T about the volume's centre.
        if (!model_.camera()) continue;
        if (!camera_reference_) camera_reference_ = *model_.camera();
        const glm::dmat3 rt = glm::transpose(glm::dmat3(m));
        CameraState cam = *camera_reference_;
        cam.position = c + rt * (camera_reference_->position - c);
        cam.focal_point = c + rt * (camera_reference_->focal_point - c);
        cam.view_up = rt * camera_reference_->view_up;
        cam.parallel_scale = model_.camera()->parallel_scale;  // the user's zoom stays
        model_.set_camera(cam);
        break;
      }
      case PropId::Plane: {
        // The plate's reference pose is the model's first plane (SceneModel::default_plane),
        // moved about the volume's centre; a step of its motion is a drag step (BSR only
        // recomposites).
        const PlaneRect ref = model_.default_plane();
        auto place = [&](const glm::dvec3& p) {
          return c + glm::dvec3(m * glm::dvec4(p - c, 1.0));
        };
        model_.set_plane({place(ref.origin), place(ref.point1), place(ref.point2)}, true);
        break;
      }
      case PropId::Wand: {
        // Poses are relative to the volume's centre.
        glm::dmat4 pose(1.0);
        pose[3] = glm::dvec4(c, 1.0);
        model_.set_prop_pose(ShownProp::Wand, pose * m);
        break;
      }
    }
    ++applied;
  }
  poses_applied_ += applied;
  return applied;
}

std::vector<std::string> TrackingController::sources() const {
  std::vector<std::string> out;
  if (replay_) out.push_back(replay_name_ + (replay_->finished() ? " (ended)" : ""));
  if (spacemouse_) {
    out.push_back(spacemouse_->connected()
                      ? "SpaceMouse " + spacemouse_->device_name() + " (drives the " +
                            spacemouse_->prop() + ")"
                      : std::string("SpaceMouse: no device found (looking once a second)"));
  }
  if (aruco_) {
    const std::string error = aruco_->error();
    out.push_back(aruco_->name() + (!error.empty()    ? " (stopped: " + error + ")"
                                    : aruco_->ended() ? std::string(" (ended)")
                                                      : std::string()));
  }
  if (!record_path_.empty()) out.push_back("recording to " + record_path_);
  return out;
}

bool TrackingController::take_sources_changed() {
  const std::vector<std::string> now = sources();
  const bool changed = sources_changed_ || now != last_sources_;
  sources_changed_ = false;
  last_sources_ = now;
  return changed;
}

}  // namespace bsr::app
