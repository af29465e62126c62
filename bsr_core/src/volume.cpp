#include "bsr/volume.hpp"

#include <algorithm>

#include <cmath>
#include <limits>
#include <sstream>

#include "bsr/error.hpp"

namespace bsr {

const char* to_string(ScalarType type) {
  switch (type) {
    case ScalarType::None:
      return "none";
    case ScalarType::UInt8:
      return "uint8";
    case ScalarType::Int8:
      return "int8";
    case ScalarType::UInt16:
      return "uint16";
    case ScalarType::Int16:
      return "int16";
    case ScalarType::Float32:
      return "float32";
  }
  return "unknown";
}

namespace {

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

void Volume::validate() const {
  for (int a = 0; a < 3; ++a) {
    if (dims[a] <= 0) {
      std::ostringstream os;
      os << "volume: dimension "
         << "xyz"[a] << " is " << dims[a] << ", must be positive";
      throw Error(os.str());
    }
    if (!std::isfinite(spacing[a]) || spacing[a] <= 0.0) {
      std::ostringstream os;
      os << "volume: spacing "
         << "xyz"[a] << " is " << spacing[a] << ", must be a positive finite number of mm";
      throw Error(os.str());
    }
  }
  // Coordinates are kept in 16 bits per axis in the surface lists.
  for (int a = 0; a < 3; ++a) {
    if (dims[a] > 65535) {
      std::ostringstream os;
      os << "volume: dimension "
         << "xyz"[a] << " is " << dims[a] << ", at most 65535 supported";
      throw Error(os.str());
    }
  }
  if (!finite(origin)) throw Error("volume: origin is not finite");
  for (int c = 0; c < 3; ++c) {
    if (!finite(direction[c])) throw Error("volume: direction matrix is not finite");
  }
  const double det = glm::determinant(direction);
  if (!(std::abs(det) > 1e-9)) throw Error("volume: direction matrix is singular");
  const auto n = static_cast<std::size_t>(voxel_count());
  if (labels.size() != n) {
    std::ostringstream os;
    os << "volume: " << labels.size() << " labels for " << dims[0] << "x" << dims[1] << "x"
       << dims[2] << " = " << n << " voxels";
    throw Error(os.str());
  }
  if (!intensity.empty() && intensity.size() != n) {
    std::ostringstream os;
    os << "volume: " << intensity.size() << " intensities but " << n << " labels";
    throw Error(os.str());
  }
}

IntensityNormalisation Volume::intensity_normalisation() const {
  IntensityNormalisation n;
  if (intensity.empty()) return n;
  const auto [lo, hi] = std::minmax_element(intensity.begin(), intensity.end());
  const float imin = *lo, imax = *hi;
  if (!std::isfinite(imin) || !std::isfinite(imax)) {
    throw Error("volume: the intensities contain NaN or infinity");
  }
  const float range = imax - imin;
  // A constant image maps to mid-grey: (I - (min - range'/2)) / range' with range' = 1.
  n.min = range > 0.0f ? imin : imin - 0.5f;
  n.scale = range > 0.0f ? 1.0f / range : 1.0f;
  return n;
}

glm::dvec3 Volume::index_to_world(const glm::dvec3& ijk) const {
  return origin + direction * (spacing * ijk);
}

glm::dvec3 Volume::world_to_index(const glm::dvec3& world) const {
  return (glm::inverse(direction) * (world - origin)) / spacing;
}

glm::dvec3 Volume::center_world() const {
  const glm::dvec3 c(static_cast<double>(dims[0] - 1) * 0.5, static_cast<double>(dims[1] - 1) * 0.5,
                     static_cast<double>(dims[2] - 1) * 0.5);
  return index_to_world(c);
}

std::array<glm::dvec3, 8> Volume::box_corners() const {
  std::array<glm::dvec3, 8> corners;
  for (std::size_t c = 0; c < corners.size(); ++c) {
    glm::dvec3 ijk;
    for (int a = 0; a < 3; ++a) {
      ijk[a] = (c >> a) & 1 ? static_cast<double>(dims[a]) - 0.5 : -0.5;
    }
    corners[c] = index_to_world(ijk);
  }
  return corners;
}

double Volume::bounding_radius_mm() const {
  const glm::dvec3 extent(static_cast<double>(dims[0]) * spacing.x,
                          static_cast<double>(dims[1]) * spacing.y,
                          static_cast<double>(dims[2]) * spacing.z);
  // direction may be oblique but not scaling beyond its column norms; use them.
  const glm::dvec3 e(extent.x * glm::length(direction[0]), extent.y * glm::length(direction[1]),
                     extent.z * glm::length(direction[2]));
  return 0.5 * glm::length(e);
}

}  // namespace bsr
