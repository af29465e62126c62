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
// The exponent's whole number for specular_power's repeated squaring, or -1 where it takes
// powf (found once per substance by Eq8, not per pixel).
inline int whole_exponent(float n) {
  return n >= 0.0f && n <= 1024.0f && n == static_cast<float>(static_cast<int>(n))
             ? static_cast<int>(n)
             : -1;
}
inline float specular_power(float x, float n, int whole) {
  if (whole >= 0) {
    float result = 1.0f;
    for (auto k = static_cast<unsigned>(whole); k != 0; k >>= 1) {
      if ((k & 1u) != 0) result *= x;
      x *= x;
    }
    return result;
  }
  return std::pow(x, n);
}
inline float specular_power(float x, float n) { return specular_power(x, n, whole_exponent(n)); }

// Eq. 8: i = I_a + I_i / (K + q.k) * (k_d (G.S) + k_s (2 (G.S)^2 - 1)^n).
// cos_theta is G.S with G already flipped toward the viewer (so it is >= 0). The specular
// base 2cos^2 - 1 = cos(2 theta) (eq. 7) is negative past 45 degrees, where a real power is
// undefined; it is clamped to 0 there (the reflected ray points away from the viewer).
// depth_from_front_mm >= 0 is q.k measured from the front of the volume; I_i is scaled by K
// so that a surface at the front receives I_i.
// Eq8 holds one substance's and light's terms as values, so that a loop over pixels neither
// reloads them past its stores nor tests the exponent per pixel (an eighth of stage 4's
// samples were that test, perf on the gyrified cortex at 512x512; with Eq8 the 256^3 head's
// shading took 0.94x, bsr_core/bench/ab.sh, 2026-12-25); shade_eq8 is the same arithmetic,
// so the same bits.
struct Eq8 {
  float ambient, diffuse, specular, exponent;
  int whole;  // whole_exponent(exponent)
  float intensity;
  bool attenuation;
  double k_mm;

  Eq8(const Substance& s, const Light& light)
      : ambient(s.ambient),
        diffuse(s.diffuse),
        specular(s.specular),
        exponent(s.specular_exponent),
        whole(whole_exponent(s.specular_exponent)),
        intensity(light.intensity),
        attenuation(light.attenuation),
        k_mm(light.attenuation_k_mm) {}

  float operator()(float cos_theta, double depth_from_front_mm) const {
    const float c = std::clamp(cos_theta, 0.0f, 1.0f);
    const float spec_base = std::max(0.0f, 2.0f * c * c - 1.0f);
    const float spec = spec_base > 0.0f ? specular_power(spec_base, exponent, whole) : 0.0f;
    float incident = intensity;
    if (attenuation) {
      const double d = std::max(0.0, depth_from_front_mm);
      incident = static_cast<float>(intensity * k_mm / (k_mm + d));
    }
    return ambient + incident * (diffuse * c + specular * spec);
  }
};

inline float shade_eq8(const Substance& s, const Light& light, float cos_theta,
                       double depth_from_front_mm) {
  return Eq8(s, light)(cos_theta, depth_from_front_mm);
}

// The center/window mapping of Table 1 on a normalised intensity, to [0, 1].
inline float apply_window(float normalised, float center, float window) {
  if (window <= 0.0f) return normalised >= center ? 1.0f : 0.0f;
  return std::clamp((normalised - (center - 0.5f * window)) / window, 0.0f, 1.0f);
}

}  // namespace bsr
