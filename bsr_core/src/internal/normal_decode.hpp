#pragma once
// Inline decoding of the 16-bit normals for the per-pixel and per-voxel kernels: arithmetic
// (octahedral) or two 256-entry tables (spherical) instead of a 65536-entry table, whose
// random reads miss the cache once per voxel.
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include <glm/glm.hpp>

#include "bsr/normal_codec.hpp"

namespace bsr::detail {

class NormalDecoder {
 public:
  explicit NormalDecoder(NormalEncoding encoding) : encoding_(encoding) {
    for (int i = 0; i < 256; ++i) {
      const double theta = i / 255.0 * std::numbers::pi;
      const double phi = i / 256.0 * 2.0 * std::numbers::pi;
      sin_theta_[static_cast<std::size_t>(i)] = static_cast<float>(std::sin(theta));
      cos_theta_[static_cast<std::size_t>(i)] = static_cast<float>(std::cos(theta));
      cos_phi_[static_cast<std::size_t>(i)] = static_cast<float>(std::cos(phi));
      sin_phi_[static_cast<std::size_t>(i)] = static_cast<float>(std::sin(phi));
    }
  }

  // Matches decode_normal() to float rounding.
  glm::vec3 operator()(std::uint16_t code) const {
    const std::size_t lo = code & 0xFFu, hi = code >> 8;
    if (encoding_ == NormalEncoding::Spherical) {
      return {sin_theta_[lo] * cos_phi_[hi], sin_theta_[lo] * sin_phi_[hi], cos_theta_[lo]};
    }
    float x = static_cast<float>(lo) * (1.0f / 127.5f) - 1.0f;
    float y = static_cast<float>(hi) * (1.0f / 127.5f) - 1.0f;
    const float z = 1.0f - std::abs(x) - std::abs(y);
    if (z < 0.0f) {
      const float fx = (1.0f - std::abs(y)) * (x >= 0.0f ? 1.0f : -1.0f);
      const float fy = (1.0f - std::abs(x)) * (y >= 0.0f ? 1.0f : -1.0f);
      x = fx;
      y = fy;
    }
    const float inv = 1.0f / std::sqrt(x * x + y * y + z * z);
    return {x * inv, y * inv, z * inv};
  }

 private:
  NormalEncoding encoding_;
  std::array<float, 256> sin_theta_{}, cos_theta_{}, cos_phi_{}, sin_phi_{};
};

}  // namespace bsr::detail
