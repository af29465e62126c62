#pragma once
// Shared helpers of the core tests: phantom scenes, seeded views, and metrics.
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "bsr/phantom.hpp"
#include "bsr/renderer.hpp"

namespace bsr::test {

using Scene = phantom::Scene;

inline Scene make_scene(std::int64_t nx, std::int64_t ny, std::int64_t nz, glm::dvec3 spacing,
                        phantom::RasterOptions options = {}) {
  const std::int64_t dims[3] = {nx, ny, nz};
  return phantom::make_head_scene(dims, spacing, options);
}

// A uniformly distributed rotation (normalised Gaussian quaternion), as a view's T_V.
inline glm::dmat3 random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const glm::dquat q = glm::normalize(glm::dquat(n(rng), n(rng), n(rng), n(rng)));
  return glm::mat3_cast(q);
}

inline double angle_deg(const glm::vec3& a, const glm::vec3& b) {
  const double c = glm::dot(glm::normalize(glm::dvec3(a)), glm::normalize(glm::dvec3(b)));
  return glm::degrees(std::acos(std::clamp(c, -1.0, 1.0)));
}

}  // namespace bsr::test
