#include "bsr_tracking/pose.hpp"

#include <cmath>

#include "bsr/view.hpp"  // bsr::orthonormalize, bsr::orthogonality_error

namespace bsr::tracking {

namespace {

Pose refused(double time_s, std::string* why, const char* reason) {
  if (why) *why = reason;
  Pose p;
  p.time_s = time_s;
  p.status = PoseStatus::Refused;
  return p;
}

}  // namespace

const char* to_string(PoseStatus s) {
  switch (s) {
    case PoseStatus::Valid:
      return "valid";
    case PoseStatus::Repaired:
      return "repaired";
    case PoseStatus::Stale:
      return "stale";
    case PoseStatus::Lost:
      return "lost";
    case PoseStatus::Refused:
      return "refused";
  }
  return "?";
}

glm::dmat4 Pose::matrix() const {
  glm::dmat4 m(glm::mat3_cast(rotation));
  m[3] = glm::dvec4(translation, 1.0);
  return m;
}

Pose pose_from_matrix(const glm::dmat4& m, double time_s, std::string* why, double repair_limit) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return refused(time_s, why, "a matrix entry is not finite");
    }
  }
  if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0) {
    return refused(time_s, why, "the last row is not 0 0 0 1 (not a rigid transform)");
  }
  const glm::dmat3 r(m);
  const double det = glm::determinant(r);
  if (!(std::abs(det) > 1e-9)) return refused(time_s, why, "the rotation is singular");
  if (det < 0.0) return refused(time_s, why, "the rotation is a reflection (det < 0)");
  const double error = orthogonality_error(r);
  if (error > repair_limit) {
    return refused(time_s, why, "the rotation is too far from orthonormal to be a measurement");
  }
  Pose p;
  p.time_s = time_s;
  p.translation = glm::dvec3(m[3]);
  if (error > 1e-6) {
    p.rotation = glm::normalize(glm::quat_cast(orthonormalize(r)));
    p.status = PoseStatus::Repaired;
    if (why) *why = "rotation re-orthonormalised";
  } else {
    p.rotation = glm::normalize(glm::quat_cast(r));
    p.status = PoseStatus::Valid;
  }
  return p;
}

Pose pose_from_parts(const glm::dvec3& t, const glm::dquat& q, double time_s, std::string* why) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(t[i])) return refused(time_s, why, "the translation is not finite");
  }
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(q[i])) return refused(time_s, why, "the quaternion is not finite");
  }
  const double len = glm::length(q);
  if (!(std::abs(len - 1.0) < 0.05)) {
    return refused(time_s, why, "the quaternion is far from unit length");
  }
  Pose p;
  p.time_s = time_s;
  p.translation = t;
  p.rotation = q / len;
  p.status = std::abs(len - 1.0) > 1e-6 ? PoseStatus::Repaired : PoseStatus::Valid;
  return p;
}

}  // namespace bsr::tracking
