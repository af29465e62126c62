#pragma once
// The render suites' scene: the phantom head on a 110 x 130 x 120 grid at 1.6 mm, made once
// per process (each suite runs as its own process per test, so once per test).
#include <cstdint>

#include "bsr_phantom/phantom.hpp"

namespace bsr::test {

inline constexpr double kRenderHeadVoxelMm = 1.6;

inline const phantom::Scene& render_head() {
  static const phantom::Scene s = [] {
    const std::int64_t dims[3] = {110, 130, 120};
    return phantom::make_head_scene(dims, glm::dvec3(kRenderHeadVoxelMm));
  }();
  return s;
}

}  // namespace bsr::test
