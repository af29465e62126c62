#pragma once
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

namespace bsr {

// Table 1's "surface character": the gradient operator that gives the voxel normals.
enum class SurfaceCharacter : std::uint8_t {
  Rough,   // central difference
  Normal,  // 3x3x3 Zucker-Hummel
  Smooth,  // 5x5x5 Zucker-Hummel
};

const char* to_string(SurfaceCharacter character);

// Every property of a substance in the paper's Table 1, plus its name and label value.
// Defaults are what a user expects on first load: visible, opaque, permeable, normal.
struct Substance {
  std::string name;
  std::uint16_t label = 0;
  glm::vec3 colour{0.8f, 0.8f, 0.8f};  // [0,1]^3
  SurfaceCharacter character = SurfaceCharacter::Normal;
  bool visible = true;
  bool permeable = true;            // removed by the clip polygon between the plane and the viewer
  float opacity = 1.0f;             // alpha in eqs. 9-10
  float ambient = 0.15f;            // I_a in eq. 8
  float diffuse = 0.7f;             // k_d
  float specular = 0.25f;           // k_s
  float specular_exponent = 16.0f;  // n
  float center = 0.5f;              // of the normalised intensity, for painting I(p) on the cut
  float window = 1.0f;

  // Throws bsr::Error naming the substance and the value out of range.
  void validate() const;
};

}  // namespace bsr
