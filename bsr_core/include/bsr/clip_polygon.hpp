#pragma once
#include <vector>

#include <glm/glm.hpp>

namespace bsr {

// What the cut shows where the clip plane passes through a permeable substance.
enum class ClipPaint {
  Intensity,  // I(p) through the substance's center/window (the paper's first option)
  Colour,     // one user-chosen clip colour, to highlight the polygon
};

// A planar convex polygon in world mm (3 to 8 vertices, in order). A polygon whose area is
// zero (collinear or coincident vertices) is valid and clips nothing.
struct ClipPolygon {
  std::vector<glm::dvec3> vertices;
  ClipPaint paint = ClipPaint::Intensity;
  glm::vec3 colour{1.0f, 1.0f, 0.0f};

  static constexpr std::size_t kMinVertices = 3;
  static constexpr std::size_t kMaxVertices = 8;

  // The rectangle vtkPlaneWidget describes by origin, point1 and point2.
  static ClipPolygon from_plane_widget(const glm::dvec3& origin, const glm::dvec3& point1,
                                       const glm::dvec3& point2);

  // Throws bsr::Error: vertex count, a non-finite vertex, not planar, not convex.
  void validate() const;
};

}  // namespace bsr
