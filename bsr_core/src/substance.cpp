#include "bsr/substance.hpp"

#include <cmath>
#include <sstream>

#include "bsr/error.hpp"
#include "bsr/light.hpp"

namespace bsr {

const char* to_string(SurfaceCharacter character) {
  switch (character) {
    case SurfaceCharacter::Rough:
      return "rough";
    case SurfaceCharacter::Normal:
      return "normal";
    case SurfaceCharacter::Smooth:
      return "smooth";
  }
  return "unknown";
}

namespace {

void check_unit(const Substance& s, const char* what, float value) {
  if (!(value >= 0.0f && value <= 1.0f)) {
    std::ostringstream os;
    os << "substance '" << s.name << "' (label " << s.label << "): " << what << " is " << value
       << ", must be in [0, 1]";
    throw Error(os.str());
  }
}

}  // namespace

void Substance::validate() const {
  for (int c = 0; c < 3; ++c) check_unit(*this, "colour component", colour[c]);
  check_unit(*this, "opacity", opacity);
  check_unit(*this, "ambient I_a", ambient);
  check_unit(*this, "diffuse k_d", diffuse);
  check_unit(*this, "specular k_s", specular);
  check_unit(*this, "center", center);
  check_unit(*this, "window", window);
  if (!(std::isfinite(specular_exponent) && specular_exponent >= 0.0f &&
        specular_exponent <= 1024.0f)) {
    std::ostringstream os;
    os << "substance '" << name << "' (label " << label << "): specular exponent n is "
       << specular_exponent << ", must be in [0, 1024]";
    throw Error(os.str());
  }
  if (label == 0) {
    throw Error("substance '" + name + "': label 0 is the background and cannot be a substance");
  }
}

void Light::validate() const {
  if (!(std::isfinite(intensity) && intensity >= 0.0f)) {
    throw Error("light: intensity must be a finite non-negative number");
  }
  if (attenuation && !(std::isfinite(attenuation_k_mm) && attenuation_k_mm > 0.0)) {
    throw Error("light: attenuation K must be a positive finite number of mm");
  }
}

}  // namespace bsr
