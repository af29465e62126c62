#pragma once
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "bsr_tracking/pose_log.hpp"
#include "bsr_tracking/spacemouse_source.hpp"
#include "bsr_vtk/tracker_bridge.hpp"
#include "model/scene_model.hpp"

namespace bsr::app {

class ArucoThread;

// The props a tracker moves.
enum class PropId : int { Head = 0, Plane = 1, Wand = 2 };
// The props' names in pose logs, ArUco configurations and the bridge: "head", "plane", "wand".
const char* to_string(PropId prop);
std::optional<PropId> parse_prop_id(const std::string& name);

// Owns the tracking side: the tracker bridge, and the sources that publish into it (a pose
// log's replay, a SpaceMouse over hidapi, ArUco markers on a thread of their own, and the
// recorder). Once a frame, tick() polls the sources and applies what the bridge holds to the
// scene model: the head turns the camera about the volume's centre, the plane carries the
// plane's rectangle (as a drag step: BSR only recomposites), the wand moves the wand model.
// No Qt: the window's timer calls tick() and shows sources() and the bridge's status.
class TrackingController {
 public:
  explicit TrackingController(SceneModel& model);
  // Stops the ArUco thread first (it publishes into the bridge), then writes a recording
  // still running; a write that fails is reported on stderr (a destructor cannot throw).
  ~TrackingController();
  TrackingController(const TrackingController&) = delete;
  TrackingController& operator=(const TrackingController&) = delete;

  vtk::TrackerBridge& bridge() { return bridge_; }
  const vtk::TrackerBridge& bridge() const { return bridge_; }

  // Throws bsr::Error for a log that cannot be read.
  void start_replay(const std::string& log_path);
  void start_replay(tracking::PoseLog log, std::string name = "replay");
  bool replay_finished() const;
  // Without a device it keeps looking once a second.
  void start_spacemouse();
  // Throws bsr::Error naming what is wrong with the configuration or its camera or video.
  void start_aruco(const std::string& config_path);
  // Throws bsr::Error now, not when the window closes, if `path` cannot take the log.
  void start_recording(const std::string& path);
  // Writes the recording (atomically) and returns how many poses it holds; 0 when none was
  // running. Throws bsr::Error naming the file.
  std::size_t stop_recording();
  const std::string& recording_path() const { return record_path_; }

  // The calibration step: the prop is held in its reference pose. Throws bsr::Error naming
  // the prop when it has no pose yet.
  void calibrate(PropId prop);
  // A session's calibrations replace the bridge's: a prop it does not calibrate has none.
  void replace_calibrations(const std::map<std::string, glm::dmat4>& calibrations);

  // One frame: the replay's and the SpaceMouse's poses into the bridge, then apply().
  // `now_s` is on vtk::TrackerBridge::now_s()'s clock. Returns how many poses moved a prop.
  std::size_t tick(double now_s);
  // What the bridge holds, applied to the model. Returns how many poses moved a prop.
  std::size_t apply();
  std::size_t poses_applied() const { return poses_applied_; }

  // One line per running source (for the panel and the status bar), and whether that list
  // changed since the last call (a device found or pulled, a video ended, a thread stopped).
  std::vector<std::string> sources() const;
  bool take_sources_changed();

 private:
  SceneModel& model_;
  vtk::TrackerBridge bridge_;
  std::unique_ptr<tracking::PoseReplay> replay_;
  std::string replay_name_;
  std::unique_ptr<tracking::SpaceMouseSource> spacemouse_;
  std::unique_ptr<ArucoThread> aruco_;
  std::string record_path_;
  bool sources_changed_ = false;
  std::vector<std::string> last_sources_;
  std::size_t poses_applied_ = 0;
  std::optional<CameraState> camera_reference_;  // the camera before the head first moved
};

}  // namespace bsr::app
