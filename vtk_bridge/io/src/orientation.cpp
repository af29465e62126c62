#include "bsr_io/orientation.hpp"

#include <algorithm>
#include <cmath>

namespace bsr::io {

char anatomical_letter(const glm::dvec3& d) {
  const glm::dvec3 a = glm::abs(d);
  const int axis = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
  static constexpr char kPositive[3] = {'L', 'P', 'S'};
  static constexpr char kNegative[3] = {'R', 'A', 'I'};
  return d[axis] >= 0.0 ? kPositive[axis] : kNegative[axis];
}

std::string axis_letters(const glm::dmat3& direction) {
  std::string s(3, '?');
  for (int c = 0; c < 3; ++c) s[c] = anatomical_letter(direction[c]);
  return s;
}

double obliquity_deg(const glm::dmat3& direction) {
  double worst = 0.0;
  for (int c = 0; c < 3; ++c) {
    const glm::dvec3 a = glm::abs(direction[c]);
    const double len = glm::length(a);
    if (!(len > 0.0)) continue;
    const double cosine = std::min(1.0, std::max({a.x, a.y, a.z}) / len);
    worst = std::max(worst, std::acos(cosine) * 180.0 / 3.14159265358979323846);
  }
  return worst;
}

}  // namespace bsr::io
