#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "bsr/view.hpp"
#include "bsr/volume.hpp"

namespace bsr::detail {

// Eq. 4 for this view, folded into one affine map from voxel index to view space:
//   t(p) = A p + b,  A = diag(1/r_V, 1/r_V, 1) R D S,  b = ... (c_V of eq. 3 included),
// with u, v in pixels (pixel centres at integer + 0.5) and w in mm. Eq. 1's T_O->V is the
// upper two rows of A (the paper writes it with row vectors, p T_O->V).
struct ViewTransform {
  glm::dmat3 a{1.0};
  glm::dvec3 b{0.0};
  glm::dmat3 rotation{1.0};  // R, world -> view
  glm::dvec3 center_world{0.0};
  glm::dvec2 center_screen{0.0};
  double pixel_mm = 1.0;
  int width = 0;
  int height = 0;
  // Depth (mm) of the front of the volume's bounding sphere: where attenuation starts.
  double front_mm = 0.0;
  // Faces toward the viewer, in surface_set.hpp's bit layout.
  std::uint8_t visible_faces = 0;
  // The voxel box's front faces as depth planes over the pixel offset from its centre:
  // depth(du, dv) = centre depth + max_k (c_k + p_k du + q_k dv), in mm. Ray/box entry.
  std::array<glm::dvec3, 3> front_planes{};
  int front_plane_count = 0;
  // The face of each plane's axis the ray leaves through (surface_set.hpp bit): by the box's
  // symmetry the exit depth is min_k (-c_k + p_k du + q_k dv).
  std::array<std::uint8_t, 3> back_face{};
  double half_depth_extent_mm = 0.0;  // half the box's extent along w
  // A's columns times each grid index: axis_terms[k][i] = a[k] * i, so that stage 2 forms
  // t(p) = ((a[0] x + a[1] y) + a[2] z) + b from three lookups, the same products and sums in
  // the same order as the product itself (the same bits), without the multiplies and the
  // integer-to-double conversions (projection_stage.cpp).
  // Filled by fill_axis_terms(), not by make().
  std::array<std::vector<glm::dvec3>, 3> axis_terms;

  static ViewTransform make(const Volume& volume, const View& view);
  // Fills axis_terms for the volume's grid, taking `storage`'s memory (the last view's tables).
  void fill_axis_terms(const Volume& volume, std::array<std::vector<glm::dvec3>, 3>& storage);

  glm::dvec3 project_world(const glm::dvec3& world) const;      // -> (u px, v px, w mm)
  glm::dvec3 unproject(double u, double v, double w_mm) const;  // -> world
};

}  // namespace bsr::detail
