// The surfaces' normal pass (internal/normal_pass.hpp).
#include "internal/normal_pass.hpp"

#include <vtkShaderProperty.h>
#include <vtkUniforms.h>

#include <cmath>

namespace bsr::vtk::detail {

namespace {

// After VTK's lighting (//VTK::Light::Impl), which set gl_FragData[0]: the normal replaces it.
constexpr const char* kNormalImpl = R"(//VTK::Light::Impl
  if (bsrNormalPass == 1) {
    gl_FragData[0] = vec4(0.5 * normalize(normalVCVSOutput) + 0.5, 1.0);
  }
)";

}  // namespace

void add_normal_pass(vtkActor* actor) {
  actor->GetShaderProperty()->AddFragmentShaderReplacement("//VTK::Light::Impl", true, kNormalImpl,
                                                           false);
  set_normal_pass(actor, false);
}

void set_normal_pass(vtkActor* actor, bool on) {
  actor->GetShaderProperty()->GetFragmentCustomUniforms()->SetUniformi("bsrNormalPass", on ? 1 : 0);
}

glm::dvec3 decode_normal(const unsigned char rgb[3]) {
  const glm::dvec3 n(rgb[0] / 127.5 - 1.0, rgb[1] / 127.5 - 1.0, rgb[2] / 127.5 - 1.0);
  // A unit vector quantised to 8 bits per component keeps its length within 1 %; the
  // background (black) has length sqrt(3).
  const double len = glm::length(n);
  if (!(std::abs(len - 1.0) < 0.05)) return glm::dvec3(0.0);
  return n / len;
}

}  // namespace bsr::vtk::detail
