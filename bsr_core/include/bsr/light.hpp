#pragma once

namespace bsr {

// The paper's light: one flat panel coincident with the view screen, rays parallel to the
// projection, so S (line of sight) is the light direction too (eqs. 5-8).
struct Light {
  float intensity = 1.0f;   // I_i
  bool attenuation = true;  // the distance term of eq. 8
  // K of eq. 8, in mm. Depth is measured from the front of the volume's bounding sphere,
  // so the denominator never reaches zero; I_i is scaled by K so the front is at I_i.
  double attenuation_k_mm = 1000.0;

  void validate() const;
};

}  // namespace bsr
