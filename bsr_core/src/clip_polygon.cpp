#include "bsr/clip_polygon.hpp"

#include <cmath>
#include <sstream>

#include "bsr/error.hpp"

namespace bsr {

const char* to_string(ClipExtent extent) {
  return extent == ClipExtent::WholePlane ? "whole-plane" : "polygon";
}

std::optional<ClipExtent> parse_clip_extent(const std::string& text) {
  if (text == "whole-plane") return ClipExtent::WholePlane;
  if (text == "polygon") return ClipExtent::Polygon;
  return std::nullopt;
}

ClipPolygon ClipPolygon::from_plane_widget(const glm::dvec3& origin, const glm::dvec3& point1,
                                           const glm::dvec3& point2) {
  ClipPolygon p;
  p.vertices = {origin, point1, point1 + (point2 - origin), point2};
  return p;
}

void ClipPolygon::validate() const {
  const std::size_t n = vertices.size();
  if (n < kMinVertices || n > kMaxVertices) {
    std::ostringstream os;
    os << "clip polygon: " << n << " vertices, must have " << kMinVertices << " to "
       << kMaxVertices;
    throw Error(os.str());
  }
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3& v = vertices[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
      std::ostringstream os;
      os << "clip polygon: vertex " << i << " is not finite";
      throw Error(os.str());
    }
    scale = std::max(scale, glm::length(v - vertices[0]));
  }
  // Newell's normal: robust for any planar polygon; its length is twice the area.
  glm::dvec3 normal(0.0);
  for (std::size_t i = 0; i < n; ++i) normal += glm::cross(vertices[i], vertices[(i + 1) % n]);
  const double len = glm::length(normal);
  if (!(len > 1e-12 * scale * scale) || scale == 0.0) return;  // zero area: clips nothing
  const glm::dvec3 unit = normal / len;
  const double tol = 1e-6 * std::max(1.0, scale);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(glm::dot(vertices[i] - vertices[0], unit)) > tol) {
      std::ostringstream os;
      os << "clip polygon: vertex " << i << " is " << glm::dot(vertices[i] - vertices[0], unit)
         << " mm off the polygon's plane; it must be planar";
      throw Error(os.str());
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 e0 = vertices[(i + 1) % n] - vertices[i];
    const glm::dvec3 e1 = vertices[(i + 2) % n] - vertices[(i + 1) % n];
    if (glm::dot(glm::cross(e0, e1), unit) < -tol * scale) {
      throw Error("clip polygon: not convex (turns the other way at vertex " +
                  std::to_string((i + 1) % n) + ")");
    }
  }
}

}  // namespace bsr
