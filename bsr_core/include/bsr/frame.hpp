#pragma once
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

namespace bsr {

// One rendered frame. Row 0 is the top of the screen; pixel (x, y) is at y * width + x.
struct Frame {
  static constexpr std::int32_t kNoSubstance = -1;
  static constexpr std::int64_t kNoVoxel = -1;

  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;       // composited colour over the background; A = opacity
  std::vector<float> depth_mm;          // view-space depth of the frontmost layer; +inf: none
  std::vector<std::int32_t> substance;  // index of the frontmost substance (or cut substance)
  std::vector<std::int64_t> voxel;      // linear voxel index under the pixel
  std::vector<glm::vec3> normal;        // world normal facing the viewer; only on request

  std::size_t pixel_count() const { return static_cast<std::size_t>(width) * height; }
};

}  // namespace bsr
