#include "internal/view_transform.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "internal/surface_set.hpp"

namespace bsr::detail {

ViewTransform ViewTransform::make(const Volume& volume, const View& view) {
  ViewTransform t;
  t.rotation = view.rotation;
  t.pixel_mm = view.pixel_mm;
  t.width = view.width;
  t.height = view.height;
  t.center_world = volume.center_world();
  // Eq. 3: c_V at the screen centre (pixel centres sit at integer + 0.5), shifted by pan.
  t.center_screen = glm::dvec2(0.5 * view.width, 0.5 * view.height) + view.pan_px;

  glm::dmat3 scale_out(1.0);
  scale_out[0][0] = 1.0 / view.pixel_mm;
  scale_out[1][1] = 1.0 / view.pixel_mm;
  glm::dmat3 s(1.0);
  for (int k = 0; k < 3; ++k) s[k][k] = volume.spacing[k];
  // Eqs. 1 and 4: scale by the voxel size, rotate by T_V, rescale by 1/r_V (w stays in mm).
  t.a = scale_out * view.rotation * volume.direction * s;
  const glm::dvec3 rel = view.rotation * (volume.origin - t.center_world);
  t.b = glm::dvec3(rel.x / view.pixel_mm + t.center_screen.x,
                   rel.y / view.pixel_mm + t.center_screen.y, rel.z);
  t.front_mm = -volume.bounding_radius_mm();

  // Box point: centre + A lambda, lambda in [-1/2, 1/2]^3. Along a pixel's ray (du, dv fixed,
  // depth dw varying) lambda = Ainv (du, dv, dw) moves with beta = Ainv's last column; the ray
  // enters through face lambda_k = -1/2 when beta_k > 0 and lambda_k = +1/2 when beta_k < 0,
  // and the entry depth is the largest of the three face depths.
  const glm::dmat3 inv = glm::inverse(t.a);
  for (int k = 0; k < 3; ++k) {
    const double beta = inv[2][k];
    const double scale_k = glm::length(t.a[k]);
    if (std::abs(beta) * scale_k < 1e-12) continue;  // face edge-on: no area, no entry
    t.visible_faces |= face_bit(k, beta > 0.0);
    t.back_face[static_cast<std::size_t>(t.front_plane_count)] = face_bit(k, beta < 0.0);
    const double c = -0.5 / std::abs(beta);
    const double p = -inv[0][k] / beta;
    const double q = -inv[1][k] / beta;
    t.front_planes[static_cast<std::size_t>(t.front_plane_count++)] = glm::dvec3(c, p, q);
  }
  t.half_depth_extent_mm = 0.5 * (std::abs(t.a[0][2]) + std::abs(t.a[1][2]) + std::abs(t.a[2][2]));
  return t;
}

void ViewTransform::fill_axis_terms(const Volume& volume,
                                    std::array<std::vector<glm::dvec3>, 3>& storage) {
  for (int k = 0; k < 3; ++k) {
    std::vector<glm::dvec3>& terms = axis_terms[static_cast<std::size_t>(k)];
    terms = std::move(storage[static_cast<std::size_t>(k)]);
    terms.resize(static_cast<std::size_t>(volume.dims[k]));
    for (std::size_t i = 0; i < terms.size(); ++i) terms[i] = a[k] * static_cast<double>(i);
  }
}

glm::dvec3 ViewTransform::project_world(const glm::dvec3& world) const {
  const glm::dvec3 r = rotation * (world - center_world);
  return {r.x / pixel_mm + center_screen.x, r.y / pixel_mm + center_screen.y, r.z};
}

glm::dvec3 ViewTransform::unproject(double u, double v, double w_mm) const {
  const glm::dvec3 r((u - center_screen.x) * pixel_mm, (v - center_screen.y) * pixel_mm, w_mm);
  return center_world + glm::transpose(rotation) * r;
}

}  // namespace bsr::detail
