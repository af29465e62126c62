#pragma once
#include <cstdint>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace bsr::tracking {

// What a source says about a prop's pose at one instant.
enum class PoseStatus : std::uint8_t {
  Valid,     // measured (or replayed) and checked
  Repaired,  // its rotation was not orthonormal within 1e-6 and was re-orthonormalised
  Stale,     // no update for longer than the source's timeout: hold, but do not move the prop
  Lost,      // the source lost the prop (marker out of view, device unplugged)
  Refused,   // the input was not a pose (NaN, infinite, reflected, singular): never applied
};

const char* to_string(PoseStatus status);

// A rigid pose in double: x_world = rotation * x_prop + translation (mm).
struct Pose {
  double time_s = 0.0;  // the source's monotonic clock
  glm::dvec3 translation{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};  // unit
  PoseStatus status = PoseStatus::Lost;

  bool usable() const { return status == PoseStatus::Valid || status == PoseStatus::Repaired; }
  glm::dmat4 matrix() const;
};

// Checks a 4x4 homogeneous matrix as a tracker delivers it and makes a pose of it. Refused
// (status Refused, `why` says what) for a non-finite entry, a last row other than 0 0 0 1, a
// singular or reflected (det < 0) rotation part, or one too far from a rotation to be a
// measurement (orthogonality error over `repair_limit`); repaired by polar decomposition (the
// nearest rotation, not Gram-Schmidt, which favours the first axis) when it is off by more
// than 1e-6 but within the limit.
Pose pose_from_matrix(const glm::dmat4& m, double time_s, std::string* why = nullptr,
                      double repair_limit = 0.05);

// The same checks on a translation and a quaternion (a quaternion far from unit length,
// or with NaN, is refused; a slightly denormal one is normalised as a repair).
Pose pose_from_parts(const glm::dvec3& translation, const glm::dquat& rotation, double time_s,
                     std::string* why = nullptr);

}  // namespace bsr::tracking
