#pragma once
// Random views for the truth measurements: written once, for the suites (tests/core) and for
// bsr-bench's stress cases (app/bench/src). Header-only: the core suites link no more than
// bsr_core.
#include <random>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace bsr::validation {

// A uniformly distributed rotation (a normalised Gaussian quaternion: the four-dimensional
// normal distribution is isotropic, so its direction is uniform on S^3, and the double cover
// makes the rotation uniform on SO(3)), as a view's T_V.
inline glm::dmat3 random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const glm::dquat q = glm::normalize(glm::dquat(n(rng), n(rng), n(rng), n(rng)));
  return glm::mat3_cast(q);
}

}  // namespace bsr::validation
