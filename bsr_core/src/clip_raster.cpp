// The clip polygon's scan conversion (part of stage 5): the paper's two clip buffers, the
// plane's depth and the object-space voxel under each interior pixel, found by transforming
// the vertices with eq. 4 and interpolating across the projected polygon.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "internal/stages.hpp"

namespace bsr::detail {

ClipRaster rasterise_clip(const Volume& volume, const ClipPolygon& polygon,
                          const ViewTransform& vt) {
  ClipRaster r;
  const std::size_t n = polygon.vertices.size();
  if (n < 3) return r;
  std::vector<glm::dvec3> q(n);  // (u px, v px, w mm)
  for (std::size_t i = 0; i < n; ++i) q[i] = vt.project_world(polygon.vertices[i]);

  // Plane in view space with u, v in mm: n . (U - U0) = 0. Newell's normal is exact for a
  // planar polygon and degrades gracefully for a near-degenerate one.
  glm::dvec3 normal(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 a(q[i].x * vt.pixel_mm, q[i].y * vt.pixel_mm, q[i].z);
    const glm::dvec3 b(q[(i + 1) % n].x * vt.pixel_mm, q[(i + 1) % n].y * vt.pixel_mm,
                       q[(i + 1) % n].z);
    normal += glm::cross(a, b);
  }
  const double len = glm::length(normal);
  if (!(len > 0.0) || !std::isfinite(len)) return r;  // zero area: clips nothing
  normal /= len;
  // Edge-on to the view: the projection has no interior (and w would be unbounded).
  if (std::abs(normal.z) < 1e-9) return r;

  // Signed area in pixels, for the winding of the edge functions.
  double area2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    area2 += q[i].x * q[(i + 1) % n].y - q[(i + 1) % n].x * q[i].y;
  }
  if (std::abs(area2) < 1e-12) return r;
  const double orient = area2 > 0.0 ? 1.0 : -1.0;

  double umin = std::numeric_limits<double>::max(), umax = -umin;
  double vmin = umin, vmax = -umin;
  for (const auto& p : q) {
    umin = std::min(umin, p.x);
    umax = std::max(umax, p.x);
    vmin = std::min(vmin, p.y);
    vmax = std::max(vmax, p.y);
  }
  // Pixel (x, y) has its centre at (x + 0.5, y + 0.5).
  const int x0 = std::max(0, static_cast<int>(std::ceil(umin - 0.5)));
  const int y0 = std::max(0, static_cast<int>(std::ceil(vmin - 0.5)));
  const int x1 = std::min(vt.width - 1, static_cast<int>(std::floor(umax - 0.5)));
  const int y1 = std::min(vt.height - 1, static_cast<int>(std::floor(vmax - 0.5)));
  if (x1 < x0 || y1 < y0) return r;

  r.active = true;
  {
    // The view-space normal back in the world, turned toward the viewer (negative w).
    const glm::dvec3 nv = normal.z > 0.0 ? -normal : normal;
    r.normal_world = glm::vec3(glm::normalize(glm::transpose(vt.rotation) * nv));
  }
  r.x0 = x0;
  r.y0 = y0;
  r.w = x1 - x0 + 1;
  r.h = y1 - y0 + 1;
  const std::size_t area = static_cast<std::size_t>(r.w) * r.h;
  r.depth_mm.assign(area, std::numeric_limits<float>::quiet_NaN());
  r.voxel.assign(area, -1);

  // w(u, v) = w0 - (n_u (U - U0) + n_v (V - V0)) / n_w, and the voxel index is affine in
  // (u, v) too: ijk = Minv (unproject(u, v, w(u, v)) - origin).
  const glm::dvec3 p0(q[0].x * vt.pixel_mm, q[0].y * vt.pixel_mm, q[0].z);
  const glm::dmat3 to_index = glm::inverse(volume.direction);
  const std::int64_t nx = volume.dims[0], ny = volume.dims[1], nz = volume.dims[2];
  for (int y = y0; y <= y1; ++y) {
    const double pv = y + 0.5;
    for (int x = x0; x <= x1; ++x) {
      const double pu = x + 0.5;
      bool inside = true;
      for (std::size_t i = 0; i < n && inside; ++i) {
        const glm::dvec3& a = q[i];
        const glm::dvec3& b = q[(i + 1) % n];
        const double e = (b.x - a.x) * (pv - a.y) - (b.y - a.y) * (pu - a.x);
        inside = e * orient >= 0.0;
      }
      if (!inside) continue;
      const double uu = pu * vt.pixel_mm, vv = pv * vt.pixel_mm;
      const double w = p0.z - (normal.x * (uu - p0.x) + normal.y * (vv - p0.y)) / normal.z;
      const std::size_t o = static_cast<std::size_t>(y - y0) * r.w + (x - x0);
      r.depth_mm[o] = static_cast<float>(w);
      const glm::dvec3 world = vt.unproject(pu, pv, w);
      const glm::dvec3 ijk = (to_index * (world - volume.origin)) / volume.spacing;
      const double fi = std::round(ijk.x), fj = std::round(ijk.y), fk = std::round(ijk.z);
      if (fi >= 0 && fj >= 0 && fk >= 0 && fi < nx && fj < ny && fk < nz) {
        r.voxel[o] = static_cast<std::int64_t>(fi) +
                     nx * (static_cast<std::int64_t>(fj) + ny * static_cast<std::int64_t>(fk));
      }
    }
  }
  return r;
}

}  // namespace bsr::detail
