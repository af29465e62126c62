// Eq. 8's specular power by repeated squaring against the library pow.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bsr/shading.hpp"
#include "bsr_phantom/phantom.hpp"

namespace bsr::test {
namespace {

// Each multiplication rounds within half an ulp (2^-24 relative), and an early rounding error
// is raised to the rest of the power: to first order the result is within 2^-24 n of x^n.
// The bound allows twice that (measured worst: printed below).
double squaring_bound(float n) { return 2.0 * std::ldexp(1.0, -24) * std::max(1.0f, n); }

TEST(Shading, SpecularPowerBySquaringMatchesPow) {
  double worst = 0.0;
  for (const float n : {0.0f, 1.0f, 2.0f, 3.0f, 7.0f, 16.0f, 64.0f, 255.0f, 1024.0f}) {
    for (int i = 1; i <= 1000; ++i) {
      const float x = 0.5f + 0.5f * static_cast<float>(i) / 1000.0f;  // (0.5, 1]
      const double want = std::pow(static_cast<double>(x), static_cast<double>(n));
      if (want < 1e-30) continue;  // below float's normal range: nothing to compare
      const double got = specular_power(x, n);
      const double rel = std::abs(got - want) / want;
      worst = std::max(worst, rel / squaring_bound(n));
      ASSERT_LE(rel, squaring_bound(n)) << "x " << x << " n " << n;
    }
  }
  std::printf("specular power by squaring: worst error %.2f of the bound 2^-23 n\n", worst);
}

TEST(Shading, SpecularPowerOfAFractionalExponentIsPow) {
  for (const float n : {0.5f, 2.5f, 16.25f, 1024.5f}) {
    EXPECT_EQ(specular_power(0.7f, n), std::pow(0.7f, n)) << "n " << n;
  }
}

// The renderer's eq. 8 (float, repeated squaring, cos 2 theta as 2 cos^2 - 1) against the
// truth's (double, mu = 2 theta and std::pow: bsr_phantom/phantom.hpp): within half an 8-bit level
// of a colour channel (1/510) over the range of every Table 1 property, the angle and the depth.
TEST(Shading, Eq8AgreesWithTheTruthsOwnWithinHalfAnOutputLevel) {
  const double kHalfLevel = 0.5 / 255.0;
  double worst = 0.0;
  for (const bool attenuation : {false, true}) {
    Light light;
    light.attenuation = attenuation;
    for (const float n : {1.0f, 2.0f, 7.0f, 16.0f, 64.0f, 200.5f, 1024.0f}) {
      for (const float ka : {0.0f, 0.3f}) {
        for (const float kd : {0.0f, 0.7f, 1.0f}) {
          for (const float ks : {0.0f, 0.5f, 1.0f}) {
            Substance s;
            s.ambient = ka;
            s.diffuse = kd;
            s.specular = ks;
            s.specular_exponent = n;
            for (int i = 0; i <= 400; ++i) {
              const double c = static_cast<double>(i) / 400.0;
              for (const double depth : {0.0, 37.5, 180.0, 900.0}) {
                const double got =
                    static_cast<double>(shade_eq8(s, light, static_cast<float>(c), depth));
                const double want = phantom::reference_eq8(s, light, c, depth);
                worst = std::max(worst, std::abs(got - want));
                ASSERT_LE(std::abs(got - want), kHalfLevel)
                    << "cos " << c << " depth " << depth << " n " << n << " ka " << ka << " kd "
                    << kd << " ks " << ks;
              }
            }
          }
        }
      }
    }
  }
  std::printf("eq. 8, renderer against the truth's: worst difference %.3g (bound %.3g)\n", worst,
              kHalfLevel);
}

}  // namespace
}  // namespace bsr::test
