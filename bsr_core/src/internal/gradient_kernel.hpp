#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "bsr/substance.hpp"

namespace bsr::detail {

// A gradient operator as a list of taps: g = sum_t coeff_t * f(p + offset_t).
struct GradientKernel {
  struct Tap {
    std::array<int, 3> offset;
    glm::dvec3 coeff;
  };
  int radius = 1;
  std::vector<Tap> taps;

  static GradientKernel zucker_hummel(int radius, const glm::dvec3& spacing);
  static GradientKernel central_difference(const glm::dvec3& spacing);
  // A Gaussian-weighted gradient over an ellipsoidal neighbourhood (gradient.cpp), exact on
  // a ramp; sigma in voxels of the finest spacing.
  static GradientKernel gaussian(double sigma_voxels, const glm::dvec3& spacing);
  // The intensity operator of a surface character: central difference, ZH 3x3x3, ZH 5x5x5.
  static GradientKernel for_character(SurfaceCharacter character, const glm::dvec3& spacing);
  // The operator for a substance's binary mask (label-only volumes, flat intensities): a
  // Gaussian gradient of sigma 1, 1.5 and 2 voxels for rough, normal and smooth.
  static GradientKernel for_mask(SurfaceCharacter character, const glm::dvec3& spacing);

  // The taps' offsets as linear indices into a grid of `dims` (x fastest), in tap order: the
  // interior fast path of apply() with them skips three multiplies per tap.
  std::vector<std::int64_t> linear_offsets(const std::int64_t dims[3]) const {
    std::vector<std::int64_t> out;
    out.reserve(taps.size());
    for (const Tap& t : taps) {
      out.push_back(t.offset[0] + dims[0] * (t.offset[1] + dims[1] * t.offset[2]));
    }
    return out;
  }

  // Interior voxels take the fast path; near the border samples clamp to the grid. `linear`
  // is linear_offsets(dims) or null. The sum runs in tap order either way, so both paths
  // give the same bits.
  template <typename Sample>
  glm::dvec3 apply(const std::int64_t dims[3], std::int64_t i, std::int64_t j, std::int64_t k,
                   Sample&& sample, const std::int64_t* linear = nullptr) const {
    const std::int64_t sx = 1;
    const std::int64_t sy = dims[0];
    const std::int64_t sz = dims[0] * dims[1];
    glm::dvec3 g(0.0);
    const bool interior = i >= radius && j >= radius && k >= radius && i + radius < dims[0] &&
                          j + radius < dims[1] && k + radius < dims[2];
    if (interior) {
      const std::int64_t base = i * sx + j * sy + k * sz;
      if (linear != nullptr) {
        for (std::size_t t = 0; t < taps.size(); ++t) {
          g += taps[t].coeff * sample(base + linear[t]);
        }
        return g;
      }
      for (const Tap& t : taps) {
        g += t.coeff * sample(base + t.offset[0] * sx + t.offset[1] * sy + t.offset[2] * sz);
      }
      return g;
    }
    for (const Tap& t : taps) {
      const std::int64_t x = std::clamp<std::int64_t>(i + t.offset[0], 0, dims[0] - 1);
      const std::int64_t y = std::clamp<std::int64_t>(j + t.offset[1], 0, dims[1] - 1);
      const std::int64_t z = std::clamp<std::int64_t>(k + t.offset[2], 0, dims[2] - 1);
      g += t.coeff * sample(x * sx + y * sy + z * sz);
    }
    return g;
  }
};

}  // namespace bsr::detail
