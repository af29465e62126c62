#include "bsr/normal_codec.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bsr {

const char* to_string(NormalEncoding encoding) {
  switch (encoding) {
    case NormalEncoding::Octahedral:
      return "octahedral";
    case NormalEncoding::Spherical:
      return "spherical";
  }
  return "unknown";
}

namespace {

constexpr double kPi = std::numbers::pi;

double sign_not_zero(double v) { return v >= 0.0 ? 1.0 : -1.0; }

// Octahedral map (Meyer et al. 2010): project onto |x|+|y|+|z| = 1, fold the lower half
// over the diagonals, then quantise each of the two coordinates in [-1, 1] to 8 bits.
glm::dvec2 oct_project(const glm::dvec3& n) {
  const double l1 = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
  glm::dvec2 p(n.x / l1, n.y / l1);
  if (n.z < 0.0) {
    p = glm::dvec2((1.0 - std::abs(p.y)) * sign_not_zero(p.x),
                   (1.0 - std::abs(p.x)) * sign_not_zero(p.y));
  }
  return p;
}

glm::dvec3 oct_unproject(double px, double py) {
  glm::dvec3 n(px, py, 1.0 - std::abs(px) - std::abs(py));
  if (n.z < 0.0) {
    const double ox = (1.0 - std::abs(n.y)) * sign_not_zero(n.x);
    const double oy = (1.0 - std::abs(n.x)) * sign_not_zero(n.y);
    n.x = ox;
    n.y = oy;
  }
  return glm::normalize(n);
}

double dequant(int q) { return static_cast<double>(q) / 127.5 - 1.0; }

glm::dvec3 oct_decode(std::uint16_t code) {
  return oct_unproject(dequant(code & 0xFF), dequant(code >> 8));
}

std::uint16_t oct_encode(const glm::dvec3& n) {
  const glm::dvec2 p = oct_project(n);
  // Rounding each coordinate is not the nearest code on the sphere; of the four codes
  // around p keep the one that decodes closest to n ("precise" octahedral encoding).
  const double fx = (p.x + 1.0) * 127.5;
  const double fy = (p.y + 1.0) * 127.5;
  const int x0 = std::clamp(static_cast<int>(std::floor(fx)), 0, 255);
  const int y0 = std::clamp(static_cast<int>(std::floor(fy)), 0, 255);
  std::uint16_t best = 0;
  double best_dot = -2.0;
  for (int dy = 0; dy <= 1; ++dy) {
    for (int dx = 0; dx <= 1; ++dx) {
      const int qx = std::min(x0 + dx, 255);
      const int qy = std::min(y0 + dy, 255);
      const auto code = static_cast<std::uint16_t>(qx | (qy << 8));
      const double d = glm::dot(oct_decode(code), n);
      if (d > best_dot) {
        best_dot = d;
        best = code;
      }
    }
  }
  return best;
}

// The paper's encoding: polar angle theta in [0, pi] and azimuth phi in [0, 2 pi), a byte
// each. Theta uses 256 levels over [0, pi] including both poles.
std::uint16_t sph_encode(const glm::dvec3& n) {
  const double theta = std::acos(std::clamp(n.z, -1.0, 1.0));
  double phi = std::atan2(n.y, n.x);
  if (phi < 0.0) phi += 2.0 * kPi;
  const int qt = std::clamp(static_cast<int>(std::lround(theta / kPi * 255.0)), 0, 255);
  const int qp = static_cast<int>(std::lround(phi / (2.0 * kPi) * 256.0)) & 0xFF;
  return static_cast<std::uint16_t>(qt | (qp << 8));
}

glm::dvec3 sph_decode(std::uint16_t code) {
  const double theta = static_cast<double>(code & 0xFF) / 255.0 * kPi;
  const double phi = static_cast<double>(code >> 8) / 256.0 * 2.0 * kPi;
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

}  // namespace

std::uint16_t encode_normal(const glm::dvec3& n, NormalEncoding encoding) {
  const double len = glm::length(n);
  const glm::dvec3 u = len > 0.0 && std::isfinite(len) ? n / len : glm::dvec3(0, 0, 1);
  return encoding == NormalEncoding::Octahedral ? oct_encode(u) : sph_encode(u);
}

glm::vec3 decode_normal(std::uint16_t code, NormalEncoding encoding) {
  return glm::vec3(encoding == NormalEncoding::Octahedral ? oct_decode(code) : sph_decode(code));
}

}  // namespace bsr
