#include "bsr_tracking/aruco_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "bsr/error.hpp"

namespace bsr::tracking {

namespace {

struct NamedDictionary {
  const char* name;
  int id;
};

constexpr NamedDictionary kDictionaries[] = {
    {"DICT_4X4_50", cv::aruco::DICT_4X4_50},
    {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
    {"DICT_4X4_250", cv::aruco::DICT_4X4_250},
    {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
    {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
    {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
    {"DICT_5X5_250", cv::aruco::DICT_5X5_250},
    {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
    {"DICT_6X6_50", cv::aruco::DICT_6X6_50},
    {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
    {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
    {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
    {"DICT_7X7_50", cv::aruco::DICT_7X7_50},
    {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
    {"DICT_7X7_250", cv::aruco::DICT_7X7_250},
    {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
    {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
};

Pose not_usable(double time_s, PoseStatus status, std::string* why, const std::string& reason) {
  if (why) *why = reason;
  Pose p;
  p.time_s = time_s;
  p.status = status;
  return p;
}

// The rotation angle between two unit quaternions (q and -q are one rotation).
double angle_between(const glm::dquat& a, const glm::dquat& b) {
  const double d = std::min(1.0, std::abs(glm::dot(a, b)));
  return 2.0 * std::acos(d);
}

// IPPE_SQUARE's object points: the marker's corners in the order the detector returns them,
// centred, z out of the marker.
std::vector<cv::Point3f> square_corners(double length) {
  const auto h = static_cast<float>(0.5 * length);
  return {{-h, h, 0.f}, {h, h, 0.f}, {h, -h, 0.f}, {-h, -h, 0.f}};
}

}  // namespace

int aruco_dictionary_id(const std::string& name) {
  for (const auto& d : kDictionaries) {
    if (name == d.name) return d.id;
  }
  std::string known;
  for (const auto& d : kDictionaries) known += std::string(known.empty() ? "" : ", ") + d.name;
  throw Error("unknown ArUco dictionary '" + name + "' (known: " + known + ")");
}

ArucoTracker::ArucoTracker(ArucoConfig config, CameraIntrinsics intrinsics)
    : config_(std::move(config)), intrinsics_(std::move(intrinsics)) {
  intrinsics_.validate("camera intrinsics");
  dictionary_ = aruco_dictionary_id(config_.dictionary);
  if (config_.targets.empty()) throw Error("ArUco: no props to track");
  if (!(config_.min_ambiguity_ratio >= 1.0)) {
    throw Error("ArUco: min_ambiguity_ratio must be at least 1");
  }
  const int codes = cv::aruco::getPredefinedDictionary(dictionary_)->bytesList.rows;
  std::set<int> used;
  std::set<std::string> props;
  for (const auto& t : config_.targets) {
    const std::string what = "ArUco prop '" + t.prop + "'";
    if (t.prop.empty()) throw Error("ArUco: a target without a prop name");
    if (!props.insert(t.prop).second) throw Error(what + ": listed twice");
    if (!(std::isfinite(t.marker_length_mm) && t.marker_length_mm > 0.0)) {
      throw Error(what + ": marker length must be positive (got " +
                  std::to_string(t.marker_length_mm) + " mm)");
    }
    if (t.markers_x < 1 || t.markers_y < 1) throw Error(what + ": a board needs 1 x 1 or more");
    // Every marker of a board is a distinct code of the dictionary, so neither side, nor the
    // count (in 64 bits: 65536 x 65536 wraps an int to 0), can exceed its size.
    if (t.markers_x > codes || t.markers_y > codes ||
        static_cast<long long>(t.markers_x) * t.markers_y > codes) {
      throw Error(what + ": a board of " + std::to_string(t.markers_x) + " x " +
                  std::to_string(t.markers_y) + " markers needs more codes than " +
                  config_.dictionary + " has (" + std::to_string(codes) + ")");
    }
    if (t.board() && !(std::isfinite(t.separation_mm) && t.separation_mm >= 0.0)) {
      throw Error(what + ": board separation must be finite and not negative");
    }
    const int n = t.markers_x * t.markers_y;
    if (t.first_id < 0 || t.first_id + n > codes) {
      throw Error(what + ": marker ids " + std::to_string(t.first_id) + "-" +
                  std::to_string(t.first_id + n - 1) + " are not all in " + config_.dictionary +
                  " (" + std::to_string(codes) + " codes)");
    }
    for (int i = 0; i < n; ++i) {
      if (!used.insert(t.first_id + i).second) {
        throw Error(what + ": marker " + std::to_string(t.first_id + i) +
                    " is already another prop's");
      }
    }
  }
  camera_matrix_ = (cv::Mat_<double>(3, 3) << intrinsics_.fx, 0.0, intrinsics_.cx, 0.0,
                    intrinsics_.fy, intrinsics_.cy, 0.0, 0.0, 1.0);
  distortion_ = intrinsics_.distortion.empty()
                    ? cv::Mat()
                    : cv::Mat(intrinsics_.distortion, true).reshape(1, 1);
}

Pose ArucoTracker::solve(const MarkerTarget& target, const std::vector<cv::Point3f>& object,
                         const std::vector<cv::Point2f>& image, double time_s, std::string* why) {
  for (const auto& p : image) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      return not_usable(time_s, PoseStatus::Refused, why, "a marker corner is not finite");
    }
  }
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat errors;
  const auto method = target.board() ? cv::SOLVEPNP_IPPE : cv::SOLVEPNP_IPPE_SQUARE;
  int solutions = 0;
  try {
    solutions = cv::solvePnPGeneric(object, image, camera_matrix_, distortion_, rvecs, tvecs, false,
                                    method, cv::noArray(), cv::noArray(), errors);
  } catch (const cv::Exception& e) {
    return not_usable(time_s, PoseStatus::Lost, why, std::string("no pose (") + e.err + ")");
  }
  // Candidates in front of the camera, with their RMS reprojection errors (px).
  struct Candidate {
    Pose pose;
    double error;
  };
  std::vector<Candidate> candidates;
  // float for float points, as OpenCV decides: read it as double whatever it chose.
  if (!errors.empty()) errors.convertTo(errors, CV_64F);
  for (int i = 0; i < solutions; ++i) {
    cv::Mat r;
    cv::Rodrigues(rvecs[static_cast<std::size_t>(i)], r);
    r.convertTo(r, CV_64F);
    cv::Mat t;
    tvecs[static_cast<std::size_t>(i)].convertTo(t, CV_64F);
    glm::dmat4 m(1.0);
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) m[col][row] = r.at<double>(row, col);
      m[3][row] = t.at<double>(row);
    }
    Pose p = pose_from_matrix(m, time_s, nullptr, 1e-3);
    if (!p.usable() || p.translation.z <= 0.0) continue;
    const double e = errors.empty() ? 0.0 : errors.at<double>(i);
    candidates.push_back({p, e});
  }
  if (candidates.empty()) return not_usable(time_s, PoseStatus::Lost, why, "no pose in front");
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.error < b.error; });
  if (!(candidates[0].error <= config_.max_reprojection_px)) {
    return not_usable(time_s, PoseStatus::Lost, why,
                      "reprojection error " + std::to_string(candidates[0].error) + " px");
  }
  std::size_t pick = 0;
  if (candidates.size() > 1) {
    const double ratio = candidates[1].error / std::max(candidates[0].error, 1e-9);
    if (ratio < config_.min_ambiguity_ratio) {
      // Both poses explain the corners: only the prop's recent past can tell them apart.
      const auto prev = previous_.find(target.prop);
      if (prev == previous_.end() || time_s - prev->second.time_s > config_.max_previous_gap_s) {
        return not_usable(time_s, PoseStatus::Lost, why, "flip ambiguous (no recent pose)");
      }
      const double a0 = angle_between(candidates[0].pose.rotation, prev->second.rotation);
      const double a1 = angle_between(candidates[1].pose.rotation, prev->second.rotation);
      pick = a1 < a0 ? 1 : 0;
    }
  }
  if (why) why->clear();
  return candidates[pick].pose;
}

Pose ArucoTracker::pose_from_corners(const std::string& prop,
                                     const std::array<glm::dvec2, 4>& corners, double time_s,
                                     std::string* why) {
  const auto it = std::find_if(config_.targets.begin(), config_.targets.end(),
                               [&](const MarkerTarget& t) { return t.prop == prop; });
  if (it == config_.targets.end()) throw Error("ArUco: no prop '" + prop + "'");
  if (it->board()) throw Error("ArUco prop '" + prop + "' is a board, not one marker");
  std::vector<cv::Point2f> image;
  image.reserve(corners.size());
  for (const auto& c : corners) {
    image.emplace_back(static_cast<float>(c.x), static_cast<float>(c.y));
  }
  Pose p = solve(*it, square_corners(it->marker_length_mm), image, time_s, why);
  if (p.usable()) previous_[prop] = p;
  return p;
}

std::vector<PoseRecord> ArucoTracker::track(const cv::Mat& frame, double time_s) {
  std::vector<PoseRecord> out;
  out.reserve(config_.targets.size());
  const bool image = !frame.empty() && frame.depth() == CV_8U &&
                     (frame.channels() == 1 || frame.channels() == 3 || frame.channels() == 4);
  if (!image) {
    const std::string reason = frame.empty() ? "empty frame" : "frame is not an 8-bit image";
    for (const auto& t : config_.targets) {
      out.push_back({t.prop, not_usable(time_s, PoseStatus::Refused, nullptr, reason)});
      reasons_[t.prop] = reason;
    }
    return out;
  }
  cv::Mat grey;
  if (frame.channels() == 3) {
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  } else if (frame.channels() == 4) {
    cv::cvtColor(frame, grey, cv::COLOR_BGRA2GRAY);
  } else {
    grey = frame;
  }
  const auto dictionary = cv::aruco::getPredefinedDictionary(dictionary_);
  auto parameters = cv::aruco::DetectorParameters::create();
  parameters->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  parameters->cornerRefinementMinAccuracy = 0.01;
  parameters->cornerRefinementMaxIterations = 100;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(grey, dictionary, corners, ids, parameters);

  for (const auto& t : config_.targets) {
    std::string why;
    Pose p;
    if (!t.board()) {
      const auto it = std::find(ids.begin(), ids.end(), t.first_id);
      if (it == ids.end()) {
        p = not_usable(time_s, PoseStatus::Lost, &why, "not in view");
      } else {
        const auto& c = corners[static_cast<std::size_t>(it - ids.begin())];
        p = solve(t, square_corners(t.marker_length_mm), c, time_s, &why);
      }
    } else {
      const auto board = cv::aruco::GridBoard::create(
          t.markers_x, t.markers_y, static_cast<float>(t.marker_length_mm),
          static_cast<float>(t.separation_mm), dictionary, t.first_id);
      std::vector<cv::Point3f> object;
      std::vector<cv::Point2f> points;
      cv::aruco::getBoardObjectAndImagePoints(board, corners, ids, object, points);
      if (points.empty()) {
        p = not_usable(time_s, PoseStatus::Lost, &why, "not in view");
      } else {
        p = solve(t, object, points, time_s, &why);
      }
    }
    if (p.usable()) previous_[t.prop] = p;
    reasons_[t.prop] = why;
    out.push_back({t.prop, p});
  }
  return out;
}

}  // namespace bsr::tracking
