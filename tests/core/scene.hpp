#pragma once
// Shared helpers of the core tests: phantom scenes, seeded views, and metrics.
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "bsr/renderer.hpp"
#include "bsr_phantom/phantom.hpp"
#include "validation/rotations.hpp"

namespace bsr::test {

using Scene = phantom::Scene;

inline Scene make_scene(std::int64_t nx, std::int64_t ny, std::int64_t nz, glm::dvec3 spacing,
                        phantom::RasterOptions options = {}) {
  const std::int64_t dims[3] = {nx, ny, nz};
  return phantom::make_head_scene(dims, spacing, options);
}

using validation::random_rotation;

inline double angle_deg(const glm::vec3& a, const glm::vec3& b) {
  const double c = glm::dot(glm::normalize(glm::dvec3(a)), glm::normalize(glm::dvec3(b)));
  return glm::degrees(std::acos(std::clamp(c, -1.0, 1.0)));
}

}  // namespace bsr::test
