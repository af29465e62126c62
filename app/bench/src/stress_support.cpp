#include "stress_support.hpp"

#include <algorithm>

namespace bsr::app {

glm::dmat3 axis_angle(glm::dvec3 axis, double angle) {
  axis = glm::normalize(axis);
  const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
  const double x = axis.x, y = axis.y, z = axis.z;
  // Rows of the rotation; glm is column-major, so build the transpose and transpose it.
  return glm::transpose(glm::dmat3(t * x * x + c, t * x * y - s * z, t * x * z + s * y,
                                   t * x * y + s * z, t * y * y + c, t * y * z - s * x,
                                   t * x * z - s * y, t * y * z + s * x, t * z * z + c));
}

double grey(const Frame& f, std::size_t i) {
  return 0.299 * f.rgba[4 * i] + 0.587 * f.rgba[4 * i + 1] + 0.114 * f.rgba[4 * i + 2];
}

double grey_rmse(const Frame& a, const Frame& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i) {
    const double d = grey(a, i) - grey(b, i);
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(a.pixel_count()));
}

bool frames_identical(const Frame& a, const Frame& b) {
  if (a.rgba != b.rgba || a.substance != b.substance || a.voxel != b.voxel) return false;
  for (std::size_t i = 0; i < a.depth_mm.size(); ++i) {
    const float x = a.depth_mm[i], y = b.depth_mm[i];
    if (!(x == y || (std::isinf(x) && std::isinf(y)))) return false;
  }
  return true;
}

bool frame_finite(const Frame& f) {
  return std::all_of(f.depth_mm.begin(), f.depth_mm.end(),
                     [](float d) { return !std::isnan(d) && d != -INFINITY; });
}

std::size_t covered(const Frame& f) {
  return static_cast<std::size_t>(
      std::count_if(f.substance.begin(), f.substance.end(), [](std::int32_t s) { return s >= 0; }));
}

phantom::Scene head(const std::int64_t dims[3], const glm::dvec3& spacing) {
  phantom::RasterOptions o;
  return phantom::make_head_scene(dims, spacing, o);
}

double fit_pixel(const Volume& v, int size) { return 2.0 * v.bounding_radius_mm() / size; }

}  // namespace bsr::app
