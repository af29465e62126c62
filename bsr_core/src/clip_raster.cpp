// The clip polygon's scan conversion (part of stage 5): the paper's two clip buffers, the
// plane's depth and the object-space voxel under each interior pixel, found by transforming
// the vertices with eq. 4 and interpolating across the projected polygon. A whole-plane cut
// (ClipExtent::WholePlane) fills the grid's projection instead: a voxel at pixel (u, v) and
// depth w is cut where w < w_plane(u, v), which over the whole screen is exactly the half-space
// in front of the plane, also when the plane is seen nearly edge-on.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

#include "internal/stages.hpp"

namespace bsr::detail {

namespace {

// The grid's box projected: its voxels' extent (Volume::box_corners, the same box the voxel
// test in rasterise_clip uses), as (u px, v px, w mm) corners. On the stack: a clip move
// allocates nothing for it.
std::array<glm::dvec3, 8> grid_projection(const Volume& volume, const ViewTransform& vt) {
  std::array<glm::dvec3, 8> box = volume.box_corners();
  for (glm::dvec3& c : box) c = vt.project_world(c);
  return box;
}

// The screen pixels whose centres (x + 0.5, y + 0.5) lie in the points' bounding box:
// [x0, x1] x [y0, y1], inclusive.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  bool empty() const { return x1 < x0 || y1 < y0; }
};
PixelBox pixel_box(const glm::dvec3* points, std::size_t count, const ViewTransform& vt) {
  assert(points && count > 0);
  double umin = std::numeric_limits<double>::max(), umax = -umin;
  double vmin = umin, vmax = -umin;
  for (const glm::dvec3* p = points; p != points + count; ++p) {
    umin = std::min(umin, p->x);
    umax = std::max(umax, p->x);
    vmin = std::min(vmin, p->y);
    vmax = std::max(vmax, p->y);
  }
  PixelBox b;
  b.x0 = std::max(0, static_cast<int>(std::ceil(umin - 0.5)));
  b.y0 = std::max(0, static_cast<int>(std::ceil(vmin - 0.5)));
  b.x1 = std::min(vt.width - 1, static_cast<int>(std::floor(umax - 0.5)));
  b.y1 = std::min(vt.height - 1, static_cast<int>(std::floor(vmax - 0.5)));
  return b;
}

// A whole-plane cut seen edge-on: the plane is a line on the screen, n_u U + n_v V = c (view
// mm), and every ray beside it lies wholly on one side. Where the side is the one the normal
// points away from, the column is cut to infinite depth (everything permeable goes, and no cut
// surface is painted: voxel -1); the other side is left outside the raster (NaN).
void rasterise_edge_on(const Volume& volume, const std::vector<glm::dvec3>& q,
                       const glm::dvec3& normal, const ViewTransform& vt, ClipRaster& r) {
  const std::array<glm::dvec3, 8> box = grid_projection(volume, vt);
  const PixelBox px = pixel_box(box.data(), box.size(), vt);
  if (px.empty()) return;
  r.active = true;
  r.normal_world = glm::vec3(glm::normalize(glm::transpose(vt.rotation) * normal));
  r.x0 = px.x0;
  r.y0 = px.y0;
  r.w = px.x1 - px.x0 + 1;
  r.h = px.y1 - px.y0 + 1;
  // Behind the cut nothing is left to find: stage 4b's test against w never passes.
  r.w00 = std::numeric_limits<double>::infinity();
  r.w_du = r.w_dv = 0.0;
  const std::size_t area = static_cast<std::size_t>(r.w) * r.h;
  assign_buffer(r.depth_mm, area, std::numeric_limits<float>::quiet_NaN());
  assign_buffer(r.voxel, area, std::int64_t{-1});
  const double cu = q[0].x * vt.pixel_mm, cv = q[0].y * vt.pixel_mm;
  for (int y = px.y0; y <= px.y1; ++y) {
    for (int x = px.x0; x <= px.x1; ++x) {
      const double side =
          normal.x * ((x + 0.5) * vt.pixel_mm - cu) + normal.y * ((y + 0.5) * vt.pixel_mm - cv);
      if (side < 0.0) {
        r.depth_mm[static_cast<std::size_t>(y - px.y0) * r.w + (x - px.x0)] =
            std::numeric_limits<float>::infinity();
      }
    }
  }
}

}  // namespace

void rasterise_clip(const Volume& volume, const ClipPolygon& polygon, const ViewTransform& vt,
                    const OccupiedBox& occupied, ClipRaster& r, int threads) {
  // Reset to inactive, keeping the buffers' memory for this raster.
  r.active = false;
  r.x0 = r.y0 = r.w = r.h = 0;
  r.w00 = r.w_du = r.w_dv = 0.0;
  const std::size_t n = polygon.vertices.size();
  if (n < 3) return;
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
  if (!(len > 0.0) || !std::isfinite(len)) return;  // zero area: clips nothing
  normal /= len;
  const bool whole_plane = polygon.extent == ClipExtent::WholePlane;
  // Edge-on to the view: a polygon's projection has no interior (and w would be unbounded);
  // the whole plane removes one side (ClipPolygon::kEdgeOnCosine).
  if (std::abs(normal.z) < ClipPolygon::kEdgeOnCosine) {
    if (whole_plane) rasterise_edge_on(volume, q, normal, vt, r);
    return;
  }

  // Signed area in pixels, for the winding of the edge functions.
  double area2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    area2 += q[i].x * q[(i + 1) % n].y - q[(i + 1) % n].x * q[i].y;
  }
  if (!whole_plane && std::abs(area2) < 1e-12) return;
  const double orient = area2 > 0.0 ? 1.0 : -1.0;

  // The raster's extent: the polygon's projection, or for a whole-plane cut the grid's, the
  // only pixels where the plane can remove or show anything.
  PixelBox px;
  if (whole_plane) {
    const std::array<glm::dvec3, 8> box = grid_projection(volume, vt);
    px = pixel_box(box.data(), box.size(), vt);
  } else {
    px = pixel_box(q.data(), q.size(), vt);
  }
  if (occupied.empty()) return;
  {
    std::array<glm::dvec3, 8> box;
    for (std::size_t c = 0; c < box.size(); ++c) {
      glm::dvec3 ijk;
      for (int a = 0; a < 3; ++a) {
        ijk[a] = (c >> a) & 1 ? occupied.hi[a] + 0.5 : occupied.lo[a] - 0.5;
      }
      box[c] = vt.project_world(volume.index_to_world(ijk));
    }
    const PixelBox data = pixel_box(box.data(), box.size(), vt);
    px.x0 = std::max(px.x0, data.x0);
    px.y0 = std::max(px.y0, data.y0);
    px.x1 = std::min(px.x1, data.x1);
    px.y1 = std::min(px.y1, data.y1);
  }
  if (px.empty()) return;
  const int x0 = px.x0, y0 = px.y0, x1 = px.x1, y1 = px.y1;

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
  assign_buffer(r.depth_mm, area, std::numeric_limits<float>::quiet_NaN());
  assign_buffer(r.voxel, area, std::int64_t{-1});

  // w(u, v) = w0 - (n_u (U - U0) + n_v (V - V0)) / n_w, and the voxel index is affine in
  // (u, v) too: ijk = Minv (unproject(u, v, w(u, v)) - origin). Both are interpolated along
  // each row from their values and steps, as the paper's scan conversion does.
  const glm::dvec3 p0(q[0].x * vt.pixel_mm, q[0].y * vt.pixel_mm, q[0].z);
  const glm::dmat3 to_index = glm::inverse(volume.direction);
  const auto plane_depth = [&](double pu, double pv) {
    return p0.z -
           (normal.x * (pu * vt.pixel_mm - p0.x) + normal.y * (pv * vt.pixel_mm - p0.y)) / normal.z;
  };
  const auto index_at = [&](double pu, double pv) {
    return (to_index * (vt.unproject(pu, pv, plane_depth(pu, pv)) - volume.origin)) /
           volume.spacing;
  };
  const double w00 = plane_depth(0.0, 0.0);
  const double w_du = plane_depth(1.0, 0.0) - w00, w_dv = plane_depth(0.0, 1.0) - w00;
  r.w00 = w00;
  r.w_du = w_du;
  r.w_dv = w_dv;
  const glm::dvec3 i00 = index_at(0.0, 0.0);
  const glm::dvec3 i_du = index_at(1.0, 0.0) - i00, i_dv = index_at(0.0, 1.0) - i00;
  const std::int64_t nx = volume.dims[0], ny = volume.dims[1], nz = volume.dims[2];
  const glm::dvec3 upper(static_cast<double>(nx) - 0.5, static_cast<double>(ny) - 0.5,
                         static_cast<double>(nz) - 0.5);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int y = y0; y <= y1; ++y) {
    const double pv = y + 0.5;
    // The row's interior: each edge function e(pu) = a + b pu must have the polygon's sign.
    double lo = x0 + 0.5, hi = x1 + 0.5;
    for (std::size_t i = 0; i < (whole_plane ? 0 : n); ++i) {
      const glm::dvec3& a = q[i];
      const glm::dvec3& b = q[(i + 1) % n];
      const double slope = -(b.y - a.y) * orient;
      const double base = ((b.x - a.x) * (pv - a.y) + (b.y - a.y) * a.x) * orient;
      if (slope > 0.0) {
        lo = std::max(lo, -base / slope);
      } else if (slope < 0.0) {
        hi = std::min(hi, -base / slope);
      } else if (base < 0.0) {
        hi = lo - 1.0;  // parallel edge with the row outside it
      }
    }
    if (hi < lo) continue;
    const int xa = std::max(x0, static_cast<int>(std::ceil(lo - 0.5)));
    const int xb = std::min(x1, static_cast<int>(std::floor(hi - 0.5)));
    float* depth_row = r.depth_mm.data() + static_cast<std::size_t>(y - y0) * r.w - x0;
    std::int64_t* voxel_row = r.voxel.data() + static_cast<std::size_t>(y - y0) * r.w - x0;
    for (int x = xa; x <= xb; ++x) {
      const double pu = x + 0.5;
      depth_row[x] = static_cast<float>(w00 + w_du * pu + w_dv * pv);
      const glm::dvec3 ijk = i00 + i_du * pu + i_dv * pv;
      // Nearest voxel, ties up; outside [-0.5, n - 0.5) the plane is beside the grid. The
      // values are >= -0.5 here, so truncating v + 0.5 rounds correctly.
      // NOLINTBEGIN(bugprone-incorrect-roundings)
      if (ijk.x >= -0.5 && ijk.y >= -0.5 && ijk.z >= -0.5 && ijk.x < upper.x && ijk.y < upper.y &&
          ijk.z < upper.z) {
        const auto fi = static_cast<std::int64_t>(ijk.x + 0.5);
        const auto fj = static_cast<std::int64_t>(ijk.y + 0.5);
        const auto fk = static_cast<std::int64_t>(ijk.z + 0.5);
        // NOLINTEND(bugprone-incorrect-roundings)
        voxel_row[x] = fi + nx * (fj + ny * fk);
      }
    }
  }
}

}  // namespace bsr::detail
