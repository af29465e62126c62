#include "model/ortho_slices.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bsr/error.hpp"

namespace bsr::app {

namespace {

// LPS: +x the patient's left, +y posterior, +z superior.
constexpr const char* kPositive[3] = {"L", "P", "S"};
constexpr const char* kNegative[3] = {"R", "A", "I"};

std::string letters_of(const glm::dvec3& d) {
  const glm::dvec3 a = glm::abs(d);
  const int first = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
  std::string out = d[first] >= 0.0 ? kPositive[first] : kNegative[first];
  int second = -1;
  for (int k = 0; k < 3; ++k) {
    if (k != first && (second < 0 || a[k] > a[second])) second = k;
  }
  // A second letter where that axis carries over a third of the (unit) direction.
  if (a[second] > 1.0 / 3.0 * glm::length(d)) {
    out += d[second] >= 0.0 ? kPositive[second] : kNegative[second];
  }
  return out;
}

}  // namespace

const char* to_string(SliceAxis axis) {
  static constexpr const char* kNames[kSliceAxisCount] = {"axial", "coronal", "sagittal"};
  return kNames[static_cast<int>(axis)];
}

WorldBox world_box(const Volume& v) {
  WorldBox box{glm::dvec3(std::numeric_limits<double>::infinity()),
               glm::dvec3(-std::numeric_limits<double>::infinity())};
  for (const glm::dvec3& p : v.box_corners()) {
    box.lo = glm::min(box.lo, p);
    box.hi = glm::max(box.hi, p);
  }
  return box;
}

PlaneRect ortho_slice(const Volume& volume, SliceAxis axis, const glm::dvec3& at) {
  const WorldBox b = world_box(volume);
  PlaneRect r;
  switch (axis) {
    case SliceAxis::Axial:  // right on screen: +x (L); up: -y (A)
      r.origin = {b.lo.x, b.hi.y, at.z};
      r.point1 = {b.hi.x, b.hi.y, at.z};
      r.point2 = {b.lo.x, b.lo.y, at.z};
      break;
    case SliceAxis::Coronal:  // right: +x (L); up: +z (S)
      r.origin = {b.lo.x, at.y, b.lo.z};
      r.point1 = {b.hi.x, at.y, b.lo.z};
      r.point2 = {b.lo.x, at.y, b.hi.z};
      break;
    case SliceAxis::Sagittal:  // right: +y (P); up: +z (S)
      r.origin = {at.x, b.lo.y, b.lo.z};
      r.point1 = {at.x, b.hi.y, b.lo.z};
      r.point2 = {at.x, b.lo.y, b.hi.z};
      break;
  }
  return r;
}

glm::dvec3 slice_normal(SliceAxis axis) {
  switch (axis) {
    case SliceAxis::Axial:
      return {0.0, 0.0, 1.0};
    case SliceAxis::Coronal:
      return {0.0, 1.0, 0.0};
    case SliceAxis::Sagittal:
      break;
  }
  return {1.0, 0.0, 0.0};
}

double slice_step_mm(const Volume& volume, SliceAxis axis) {
  // Grid axis k advances spacing_k * direction_k; a step of it moves |direction_k . n| *
  // spacing_k along the normal, so the grid's slices are spacing_k / |direction_k . n| apart
  // along it. The smallest of those over the axes that reach the normal at all.
  const glm::dvec3 n = slice_normal(axis);
  double step = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const double along = std::abs(glm::dot(volume.direction[k], n));
    if (along > 1e-6) step = std::min(step, volume.spacing[k] / along);
  }
  return std::isfinite(step) ? step
                             : std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
}

EdgeLetters edge_letters(const PlaneRect& rect) {
  const glm::dvec3 right = rect.point1 - rect.origin;
  const glm::dvec3 up = rect.point2 - rect.origin;
  return {letters_of(-right), letters_of(right), letters_of(up), letters_of(-up)};
}

glm::dvec3 rect_point(const PlaneRect& rect, double s, double t) {
  return rect.origin + s * (rect.point1 - rect.origin) + t * (rect.point2 - rect.origin);
}

glm::dvec3 rect_coordinates(const PlaneRect& rect, const glm::dvec3& world) {
  const glm::dvec3 e1 = rect.point1 - rect.origin;
  const glm::dvec3 e2 = rect.point2 - rect.origin;
  const glm::dvec3 n = glm::cross(e1, e2);
  const double area = glm::length(n);
  if (!(area > 0.0)) throw Error("slice: the rectangle spans no area");
  const glm::dvec3 d = world - rect.origin;
  // Solve d = s e1 + t e2 + off n/|n| by the Gram matrix of e1, e2 (the edges need not be
  // perpendicular).
  const double a = glm::dot(e1, e1), b = glm::dot(e1, e2), c = glm::dot(e2, e2);
  const double p = glm::dot(d, e1), q = glm::dot(d, e2);
  const double det = a * c - b * b;
  return {(p * c - q * b) / det, (q * a - p * b) / det, glm::dot(d, n) / area};
}

glm::dvec3 clamp_to_box(const WorldBox& box, const glm::dvec3& p) {
  return glm::clamp(p, box.lo, box.hi);
}

std::optional<double> scale_bar_mm(double max_mm) {
  if (!(max_mm > 0.0) || !std::isfinite(max_mm)) return std::nullopt;
  const double decade = std::pow(10.0, std::floor(std::log10(max_mm)));
  for (const double m : {5.0, 2.0, 1.0}) {
    if (m * decade <= max_mm) return m * decade;
  }
  return decade;
}

}  // namespace bsr::app
