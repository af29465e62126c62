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

// An ellipsoid centred on the world origin (a shell where `inner` > 0: the points of the
// ellipsoid at least `inner` mm from the centre), box-sampled on a grid of `spacing` with
// `margin_mm` of background round it: each voxel the fraction of its box inside (4 sub-samples
// per finest spacing on every axis: 4 x 4 x 20 at 1/1/5, so that a fraction resolves a
// boundary to about 0.25 mm on thick slices too, not to the 1.25 mm of 4 across 5 mm),
// labelled 1 by majority, and with that fraction times 100 as its intensity
// when `with_intensity`.
struct Ellipsoid {
  glm::dvec3 radii;
  double inner = 0.0;
};

inline std::shared_ptr<const Volume> box_sampled(const Ellipsoid& e, const glm::dvec3& spacing,
                                                 bool with_intensity, double margin_mm) {
  auto v = std::make_shared<Volume>();
  for (int a = 0; a < 3; ++a) {
    v->dims[a] = static_cast<std::int64_t>(std::ceil((2.0 * e.radii[a] + margin_mm) / spacing[a]));
  }
  v->spacing = spacing;
  v->origin = -0.5 * glm::dvec3(v->dims[0] - 1, v->dims[1] - 1, v->dims[2] - 1) * spacing;
  v->labels.assign(static_cast<std::size_t>(v->voxel_count()), 0);
  if (with_intensity) {
    v->intensity.assign(v->labels.size(), 0.0f);
    v->intensity_type = ScalarType::Float32;
  }
  const double finest = std::min({spacing.x, spacing.y, spacing.z});
  int sub[3];
  for (int a = 0; a < 3; ++a) sub[a] = 4 * static_cast<int>(std::lround(spacing[a] / finest));
  std::size_t i = 0;
  for (std::int64_t z = 0; z < v->dims[2]; ++z) {
    for (std::int64_t y = 0; y < v->dims[1]; ++y) {
      for (std::int64_t x = 0; x < v->dims[0]; ++x, ++i) {
        int in = 0;
        for (int c = 0; c < sub[2]; ++c) {
          for (int b = 0; b < sub[1]; ++b) {
            for (int a = 0; a < sub[0]; ++a) {
              const glm::dvec3 p =
                  v->index_to_world(glm::dvec3(static_cast<double>(x) + (a + 0.5) / sub[0] - 0.5,
                                               static_cast<double>(y) + (b + 0.5) / sub[1] - 0.5,
                                               static_cast<double>(z) + (c + 0.5) / sub[2] - 0.5));
              in += glm::length(p / e.radii) <= 1.0 && glm::length(p) >= e.inner ? 1 : 0;
            }
          }
        }
        const double f = static_cast<double>(in) / (sub[0] * sub[1] * sub[2]);
        v->labels[i] = f >= 0.5 ? 1 : 0;
        if (with_intensity) v->intensity[i] = static_cast<float>(100.0 * f);
      }
    }
  }
  return v;
}

}  // namespace bsr::test
