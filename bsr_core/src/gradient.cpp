#include "bsr/gradient.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <vector>

#include "bsr/error.hpp"
#include "internal/gradient_kernel.hpp"

namespace bsr {

namespace detail {

// Zucker-Hummel style operators of radius R over the (2R+1)^3 neighbourhood. Each tap d
// carries the basis d/|d| of ZH, i.e. weight w_d = 1/|S d| on d_k for component k, where S
// scales by the spacing so distances are physical. Component k is then
//   g_k = sum_d w_d d_k I(p + d) / (s_k sum_d w_d d_k^2),
// which on a ramp I = a . (S x) gives exactly a_k: the symmetric sums of w_d d_k and
// w_d d_k d_j (j != k) vanish. Without the per-axis denominator an anisotropic grid tilts
// every normal toward the fine axes (about 19 degrees on 1/1/2.5 for 3x3x3).
GradientKernel GradientKernel::zucker_hummel(int radius, const glm::dvec3& spacing) {
  GradientKernel k;
  k.radius = radius;
  glm::dvec3 denom(0.0);
  std::vector<std::array<int, 3>> offsets;
  std::vector<double> weights;
  for (int dz = -radius; dz <= radius; ++dz) {
    for (int dy = -radius; dy <= radius; ++dy) {
      for (int dx = -radius; dx <= radius; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const glm::dvec3 phys = spacing * glm::dvec3(dx, dy, dz);
        const double w = 1.0 / glm::length(phys);
        offsets.push_back({dx, dy, dz});
        weights.push_back(w);
        denom += w * glm::dvec3(dx * dx, dy * dy, dz * dz) * spacing;
      }
    }
  }
  for (std::size_t t = 0; t < offsets.size(); ++t) {
    const auto& o = offsets[t];
    k.taps.push_back({o, weights[t] * glm::dvec3(o[0], o[1], o[2]) / denom});
  }
  return k;
}

GradientKernel GradientKernel::central_difference(const glm::dvec3& spacing) {
  GradientKernel k;
  k.radius = 1;
  for (int a = 0; a < 3; ++a) {
    std::array<int, 3> plus{0, 0, 0};
    std::array<int, 3> minus{0, 0, 0};
    plus[a] = 1;
    minus[a] = -1;
    glm::dvec3 c(0.0);
    c[a] = 1.0 / (2.0 * spacing[a]);
    k.taps.push_back({plus, c});
    k.taps.push_back({minus, -c});
  }
  return k;
}

GradientKernel GradientKernel::for_character(SurfaceCharacter character, const glm::dvec3& spacing,
                                             int extra_radius) {
  switch (character) {
    case SurfaceCharacter::Rough:
      return extra_radius == 0 ? central_difference(spacing) : zucker_hummel(extra_radius, spacing);
    case SurfaceCharacter::Normal:
      return zucker_hummel(1 + extra_radius, spacing);
    case SurfaceCharacter::Smooth:
      return zucker_hummel(2 + extra_radius, spacing);
  }
  throw Error("gradient: unknown surface character");
}

}  // namespace detail

glm::dvec3 intensity_gradient(const Volume& volume, std::int64_t i, std::int64_t j, std::int64_t k,
                              SurfaceCharacter character) {
  if (!volume.has_intensity()) throw Error("gradient: the volume has no intensities");
  const auto kernel = detail::GradientKernel::for_character(character, volume.spacing, 0);
  const float* data = volume.intensity.data();
  return kernel.apply(volume.dims, i, j, k,
                      [data](std::int64_t idx) { return static_cast<double>(data[idx]); });
}

}  // namespace bsr
