#include "bsr/view.hpp"

#include <cmath>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "bsr/error.hpp"

namespace bsr {

namespace {

glm::dmat3 from_axes(const glm::dvec3& u, const glm::dvec3& v, const glm::dvec3& w) {
  // Rows u, v, w: q = R x gives (u.x, v.x, w.x).
  return glm::transpose(glm::dmat3(u, v, w));
}

glm::dvec3 row(const glm::dmat3& m, int r) { return {m[0][r], m[1][r], m[2][r]}; }

glm::dvec3 rotate(const glm::dvec3& x, const glm::dvec3& axis, double deg) {
  const glm::dmat4 r = glm::rotate(glm::dmat4(1.0), glm::radians(deg), glm::normalize(axis));
  return glm::dvec3(r * glm::dvec4(x, 0.0));
}

// vtkPerspectiveTransform::SetupCamera's frame: sideways = up x n, up' = n x sideways,
// with n pointing from the focal point to the camera.
glm::dmat3 frame_from(const glm::dvec3& to_camera, const glm::dvec3& up) {
  const glm::dvec3 n = glm::normalize(to_camera);
  const glm::dvec3 u = glm::normalize(glm::cross(up, n));
  const glm::dvec3 up_ortho = glm::cross(n, u);
  return from_axes(u, -up_ortho, -n);
}

}  // namespace

View View::anterior(int width, int height, double pixel_mm) {
  View v;
  v.width = width;
  v.height = height;
  v.pixel_mm = pixel_mm;
  v.rotation = from_axes({1, 0, 0}, {0, 0, -1}, {0, 1, 0});
  return v;
}

glm::dvec3 View::right() const { return row(rotation, 0); }
glm::dvec3 View::down() const { return row(rotation, 1); }
glm::dvec3 View::forward() const { return row(rotation, 2); }

View View::orbited(double azimuth_deg, double elevation_deg, double roll_deg) const {
  View out = *this;
  glm::dvec3 to_camera = -forward();
  glm::dvec3 up = -down();
  // vtkCamera::Azimuth: the camera position rotates about the view-up.
  to_camera = rotate(to_camera, up, azimuth_deg);
  glm::dmat3 r = frame_from(to_camera, up);
  // vtkCamera::Elevation: about minus the camera's right axis (view transform row 0);
  // VTK leaves the view-up as it was, and the next frame orthogonalises it.
  to_camera = rotate(to_camera, -row(r, 0), elevation_deg);
  r = frame_from(to_camera, up);
  // vtkCamera::Roll: the view-up rotates about the direction of projection by the angle.
  const glm::dvec3 dop = row(r, 2);
  up = rotate(-row(r, 1), dop, roll_deg);
  out.rotation = frame_from(to_camera, up);
  return out;
}

void View::validate() const {
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) {
      if (!std::isfinite(rotation[c][r])) throw Error("view: T_V has a non-finite entry");
    }
  }
  const double det = glm::determinant(rotation);
  if (!(std::abs(det) > 1e-9)) throw Error("view: T_V is singular");
  if (det < 0.0) throw Error("view: T_V is a reflection (determinant < 0), not a rotation");
  const double err = orthogonality_error(rotation);
  if (err > 1e-3) {
    std::ostringstream os;
    os << "view: T_V is not a rotation (orthogonality error " << err
       << "); re-orthonormalise it with bsr::orthonormalize";
    throw Error(os.str());
  }
  if (!(std::isfinite(pixel_mm) && pixel_mm > 0.0)) {
    std::ostringstream os;
    os << "view: pixel size r_V is " << pixel_mm << ", must be a positive finite number of mm";
    throw Error(os.str());
  }
  if (width <= 0 || height <= 0 || width > kMaxSize || height > kMaxSize) {
    std::ostringstream os;
    os << "view: output size " << width << "x" << height << " is outside 1.." << kMaxSize;
    throw Error(os.str());
  }
  if (!std::isfinite(pan_px.x) || !std::isfinite(pan_px.y)) throw Error("view: pan is not finite");
}

double orthogonality_error(const glm::dmat3& m) {
  const glm::dmat3 e = glm::transpose(m) * m - glm::dmat3(1.0);
  double worst = 0.0;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) worst = std::max(worst, std::abs(e[c][r]));
  }
  return worst;
}

glm::dmat3 orthonormalize(const glm::dmat3& m) {
  // Newton iteration for the orthogonal polar factor, X <- (X + X^-T) / 2; quadratic
  // convergence from any non-singular start, and it treats all three axes alike.
  glm::dmat3 x = m;
  for (int it = 0; it < 30; ++it) {
    const double det = glm::determinant(x);
    if (!(std::abs(det) > 1e-300) || !std::isfinite(det)) {
      throw Error("orthonormalize: matrix is singular or not finite");
    }
    const glm::dmat3 next = 0.5 * (x + glm::transpose(glm::inverse(x)));
    double change = 0.0;
    for (int c = 0; c < 3; ++c) change = std::max(change, glm::length(next[c] - x[c]));
    x = next;
    if (change < 1e-15) break;
  }
  return x;
}

}  // namespace bsr
