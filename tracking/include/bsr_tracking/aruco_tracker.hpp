#pragma once
#include <array>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "bsr_tracking/camera_intrinsics.hpp"
#include "bsr_tracking/pose_log.hpp"

namespace bsr::tracking {

// What a prop carries: one ArUco marker, or a GridBoard of markers_x x markers_y markers
// numbered from first_id row by row. Lengths in mm, so poses come out in mm.
struct MarkerTarget {
  std::string prop;
  int first_id = 0;
  int markers_x = 1, markers_y = 1;  // 1 x 1: a single marker
  double marker_length_mm = 0.0;
  double separation_mm = 0.0;  // between a board's markers
  bool board() const { return markers_x > 1 || markers_y > 1; }
};

struct ArucoConfig {
  std::string dictionary = "DICT_4X4_50";  // any of OpenCV's predefined dictionaries
  std::vector<MarkerTarget> targets;
  // A planar target seen from the front has two poses that project almost alike (the
  // "flip"). IPPE returns both with their reprojection errors; the better one is taken only
  // when the other's error is at least this many times larger. Otherwise the pose nearer the
  // prop's previous one is taken, and with no previous pose the frame is not used.
  double min_ambiguity_ratio = 3.0;
  double max_previous_gap_s = 0.5;   // how old a previous pose may be to settle a flip
  double max_reprojection_px = 2.0;  // a fit worse than this is not the target
};

// The OpenCV id of a predefined dictionary by its name ("DICT_4X4_50", "DICT_6X6_250",
// "DICT_ARUCO_ORIGINAL", ...). Throws bsr::Error for an unknown name.
int aruco_dictionary_id(const std::string& name);

// ArUco markers as a pose source. Every detection runs with sub-pixel corner refinement;
// every pose comes from cv::solvePnPGeneric with SOLVEPNP_IPPE_SQUARE for a single marker
// (SOLVEPNP_IPPE for a board) directly: this OpenCV build's estimatePoseSingleMarkers ignores
// its method and seeds ITERATIVE with zero, measured 2.08 m away for a true 0.50 m.
// A pose is the target in the camera's frame (x right, y down, z forward; mm). A single
// marker's frame is centred on it, x to its right, y up its face, z out of it; a board's is
// OpenCV 4.6's: origin at the first marker's top-left corner, x right, y down, z into it.
// A prop's calibration (in the session) takes either to the prop.
class ArucoTracker {
 public:
  // Throws bsr::Error for bad intrinsics, an unknown dictionary, no targets, a marker length
  // that is not positive, an id outside the dictionary, or two props sharing a marker.
  ArucoTracker(ArucoConfig config, CameraIntrinsics intrinsics);

  // One pose per target: Valid where it was found and unambiguous; Lost (with `why`) where it
  // was not seen or its flip could not be settled; Refused for a frame that is not an image
  // (empty, or not 8-bit with 1, 3 or 4 channels).
  std::vector<PoseRecord> track(const cv::Mat& frame, double time_s);

  // The pose step alone, for corners from elsewhere: a single marker's four corners in
  // OpenCV's order (top-left, top-right, bottom-right, bottom-left as printed). A corner
  // that is not finite is Refused.
  Pose pose_from_corners(const std::string& prop, const std::array<glm::dvec2, 4>& corners,
                         double time_s, std::string* why = nullptr);

  const ArucoConfig& config() const { return config_; }
  // Why each target's last pose was not Valid ("not in view", "flip ambiguous", ...).
  const std::map<std::string, std::string>& last_reasons() const { return reasons_; }

 private:
  Pose solve(const MarkerTarget& target, const std::vector<cv::Point3f>& object,
             const std::vector<cv::Point2f>& image, double time_s, std::string* why);

  ArucoConfig config_;
  CameraIntrinsics intrinsics_;
  cv::Mat camera_matrix_, distortion_;
  int dictionary_ = 0;
  std::map<std::string, Pose> previous_;
  std::map<std::string, std::string> reasons_;
};

}  // namespace bsr::tracking
