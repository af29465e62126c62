#pragma once
// The three orthogonal slices through the crosshair (axial, coronal, sagittal), with no Qt:
// where each lies in the world, how it is laid on screen, and the letters at its edges. The
// slices are the world's (LPS) planes, as 3D Slicer's default slice views are, over the
// volume's world bounding box, so an oblique grid is resliced rather than shown in its index
// planes.
#include <array>
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "bsr/volume.hpp"
#include "model/scene_model.hpp"

namespace bsr::app {

enum class SliceAxis : int { Axial = 0, Coronal = 1, Sagittal = 2 };
inline constexpr int kSliceAxisCount = 3;
// "axial", "coronal", "sagittal".
const char* to_string(SliceAxis axis);

// The box in world mm (LPS) that holds every voxel's box (corners of the index box
// [-0.5, dims - 0.5] on each axis).
struct WorldBox {
  glm::dvec3 lo{0.0}, hi{0.0};
};
WorldBox world_box(const Volume& volume);

// The slice through `at` across the whole box, as a rectangle plane_slice draws (origin the
// bottom-left corner, point1 the bottom-right, point2 the top-left), in radiology's display
// convention: axial seen from the feet (anterior up, the patient's right on the left),
// coronal from the front (superior up, right on the left), sagittal from the patient's left
// (superior up, anterior on the left).
PlaneRect ortho_slice(const Volume& volume, SliceAxis axis, const glm::dvec3& at);

// The world direction a slice looks along (its normal; LPS +z, +y, +x for axial, coronal,
// sagittal), and the distance between two of the grid's slices along it: the smallest
// spacing whose grid axis has a component along it (an oblique grid's slices are closer).
glm::dvec3 slice_normal(SliceAxis axis);
double slice_step_mm(const Volume& volume, SliceAxis axis);

// The patient-side letters at a rectangle's four edges (R/L, A/P, S/I, LPS world): each the
// side its edge faces, two letters where a second axis carries over a third of the
// direction (an oblique plane's "LA").
struct EdgeLetters {
  std::string left, right, top, bottom;
};
EdgeLetters edge_letters(const PlaneRect& rect);

// A point of the rectangle from its unit coordinates (s right from origin, t up from origin),
// and back: the (s, t) of the point's projection, and its distance off the plane.
glm::dvec3 rect_point(const PlaneRect& rect, double s, double t);
glm::dvec3 rect_coordinates(const PlaneRect& rect, const glm::dvec3& world);  // s, t, off

// The crosshair kept inside the box (a click outside a slice's grid lands on its edge).
glm::dvec3 clamp_to_box(const WorldBox& box, const glm::dvec3& p);

// A scale bar's length: the longest of 1, 2 or 5 times a power of ten millimetres that fits
// in `max_mm`; nullopt where max_mm is not > 0.
std::optional<double> scale_bar_mm(double max_mm);

}  // namespace bsr::app
