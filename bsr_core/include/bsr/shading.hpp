#pragma once
#include <algorithm>
#include <cmath>

#include "bsr/light.hpp"
#include "bsr/substance.hpp"

namespace bsr {

// x^n for the specular term. Table 1's exponents are whole numbers in practice, and for
// those repeated squaring (at most 20 multiplications for n <= 1024) is cheaper than powf,
// which shading calls once per pixel. A rounding error made early is raised to the rest of the
// power, so the result is within about n float ulps (relative 2^-24 n: 1e-6 for the default
// n = 16, 6e-5 for n = 1024), far under the 8-bit output's step of 1/255.
inline float specular_power(float x, float n) {
  if (n >= 0.0f && n <= 1024.0f && n == static_cast<float>(static_cast<int>(n))) {
    float result = 1.0f;
    for (auto k = static_cast<unsigned>(n); k != 0; k >>= 1) {
      if ((k & 1u) != 0) result *= x;
      x *= x;
    }
    return result;
  }
  return std::pow(x, n);
}

// Eq. 8: i = I_a + I_i / (K + q.k) * (k_d (G.S) + k_s (2 (G.S)^2 - 1)^n).
// cos_theta is G.S with G already flipped toward the viewer (so it is >= 0). The specular
// base 2cos^2 - 1 = cos(2 theta) (eq. 7) is negative past 45 degrees, where a real power is
// undefined; it is clamped to 0 there (the reflected ray points away from the viewer).
// depth_from_front_mm >= 0 is q.k measured from the front of the volume; I_i is scaled by K
// so that a surface at the front receives I_i.
inline float shade_eq8(const Substance& s, const Light& light, float cos_theta,
                       double depth_from_front_mm) {
  const float c = std::clamp(cos_theta, 0.0f, 1.0f);
  const float spec_base = std::max(0.0f, 2.0f * c * c - 1.0f);
  const float spec = spec_base > 0.0f ? specular_power(spec_base, s.specular_exponent) : 0.0f;
  float incident = light.intensity;
  if (light.attenuation) {
    const double d = std::max(0.0, depth_from_front_mm);
    incident =
        static_cast<float>(light.intensity * light.attenuation_k_mm / (light.attenuation_k_mm + d));
  }
  return s.ambient + incident * (s.diffuse * c + s.specular * spec);
}

// The center/window mapping of Table 1 on a normalised intensity, to [0, 1].
inline float apply_window(float normalised, float center, float window) {
  if (window <= 0.0f) return normalised >= center ? 1.0f : 0.0f;
  return std::clamp((normalised - (center - 0.5f * window)) / window, 0.0f, 1.0f);
}

}  // namespace bsr
