#pragma once
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace bsr {

// What the cut shows where the clip plane passes through a permeable substance.
enum class ClipPaint {
  Intensity,  // I(p) through the substance's center/window (the paper's first option)
  Colour,     // one user-chosen clip colour, to highlight the polygon
};

// How far a cut reaches across its plane. Either way it removes what lies in front of the
// plane as the viewer sees it.
enum class ClipExtent {
  Polygon,     // only inside the polygon's projection on the screen: the paper's cutting tool
  WholePlane,  // everywhere on the plane through the polygon: a half-space, as a VTK clipping
               // plane cuts, so that every view of one scene shows the same cut
};
// "polygon" and "whole-plane", as options and sessions spell them.
const char* to_string(ClipExtent extent);
std::optional<ClipExtent> parse_clip_extent(const std::string& text);

// A planar convex polygon in world mm (3 to 8 vertices, in order). A polygon whose area is
// zero (collinear or coincident vertices) is valid and clips nothing; with
// ClipExtent::WholePlane the vertices only place the plane.
struct ClipPolygon {
  std::vector<glm::dvec3> vertices;
  ClipExtent extent = ClipExtent::Polygon;
  ClipPaint paint = ClipPaint::Intensity;
  glm::vec3 colour{1.0f, 1.0f, 0.0f};

  static constexpr std::size_t kMinVertices = 3;
  static constexpr std::size_t kMaxVertices = 8;
  // Seen edge-on: |cos| of the angle between the polygon's unit normal and the direction of
  // view below this. "In front of the plane" is then no side; a whole-plane cut keeps the side
  // the polygon's normal points to (right-handed about its vertices' order: for a plane
  // widget's rectangle, (point1 - origin) x (point2 - origin)) and removes the other, in every
  // view; a polygon cut removes nothing (its projection has no interior).
  static constexpr double kEdgeOnCosine = 1e-9;

  // The rectangle vtkPlaneWidget describes by origin, point1 and point2.
  static ClipPolygon from_plane_widget(const glm::dvec3& origin, const glm::dvec3& point1,
                                       const glm::dvec3& point2);

  // Throws bsr::Error: vertex count, a non-finite vertex, not planar, not convex.
  void validate() const;
};

}  // namespace bsr
