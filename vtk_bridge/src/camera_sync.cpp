#include "bsr_vtk/camera_sync.hpp"

#include <algorithm>
#include <limits>

#include "bsr/error.hpp"

namespace bsr::vtk {

void apply_view(vtkCamera* camera, const Volume& volume, const View& view) {
  view.validate();
  const double radius = volume.bounding_radius_mm();
  // The world point under the screen centre: the grid's centre less the pan (eq. 3).
  const glm::dvec3 c = volume.center_world() - view.pan_px.x * view.pixel_mm * view.right() -
                       view.pan_px.y * view.pixel_mm * view.down();
  const double distance = 4.0 * radius + 1.0;
  const glm::dvec3 eye = c - distance * view.forward();
  const glm::dvec3 up = -view.down();
  camera->ParallelProjectionOn();
  camera->SetFocalPoint(c.x, c.y, c.z);
  camera->SetPosition(eye.x, eye.y, eye.z);
  camera->SetViewUp(up.x, up.y, up.z);
  camera->SetParallelScale(0.5 * view.height * view.pixel_mm);
  camera->SetClippingRange(distance - 2.0 * radius - 1.0, distance + 2.0 * radius + 1.0);
}

View view_from_camera(vtkCamera* camera, const Volume& volume, int width, int height) {
  if (!camera->GetParallelProjection()) {
    throw Error("camera: BSR is orthographic; the camera must use parallel projection");
  }
  double dop[3], up[3], fp[3];
  camera->GetDirectionOfProjection(dop);
  camera->GetViewUp(up);
  camera->GetFocalPoint(fp);
  const glm::dvec3 w = glm::normalize(glm::dvec3(dop[0], dop[1], dop[2]));
  // The view-up need not be perpendicular to the direction of projection in VTK.
  glm::dvec3 v = -glm::dvec3(up[0], up[1], up[2]);
  v = glm::normalize(v - glm::dot(v, w) * w);
  const glm::dvec3 u = glm::cross(v, w);
  View view;
  view.width = width;
  view.height = height;
  view.pixel_mm = 2.0 * camera->GetParallelScale() / height;
  // Rows of T_V are u, v, w (glm is column-major).
  view.rotation = glm::transpose(glm::dmat3(u, v, w));
  view.rotation = orthonormalize(view.rotation);
  const glm::dvec3 offset = volume.center_world() - glm::dvec3(fp[0], fp[1], fp[2]);
  view.pan_px =
      glm::dvec2(glm::dot(offset, view.right()), glm::dot(offset, view.down())) / view.pixel_mm;
  view.validate();
  return view;
}

void world_bounds(const Volume& volume, double bounds[6]) {
  for (std::size_t a = 0; a < 3; ++a) {
    bounds[2 * a] = std::numeric_limits<double>::infinity();
    bounds[2 * a + 1] = -std::numeric_limits<double>::infinity();
  }
  for (int corner = 0; corner < 8; ++corner) {
    glm::dvec3 ijk(-0.5);
    for (int a = 0; a < 3; ++a) {
      if (corner & (1 << a)) ijk[a] = static_cast<double>(volume.dims[a]) - 0.5;
    }
    const glm::dvec3 p = volume.index_to_world(ijk);
    for (std::size_t a = 0; a < 3; ++a) {
      const auto c = static_cast<glm::length_t>(a);
      bounds[2 * a] = std::min(bounds[2 * a], p[c]);
      bounds[2 * a + 1] = std::max(bounds[2 * a + 1], p[c]);
    }
  }
}

glm::dmat4 to_glm(vtkMatrix4x4* matrix) {
  glm::dmat4 g(1.0);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) g[c][r] = matrix->GetElement(r, c);
  }
  return g;
}

vtkSmartPointer<vtkMatrix4x4> to_vtk_matrix(const glm::dmat4& matrix) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m->SetElement(r, c, matrix[c][r]);
  }
  return m;
}

}  // namespace bsr::vtk
