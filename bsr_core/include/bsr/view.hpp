#pragma once
#include <glm/glm.hpp>

namespace bsr {

// An orthographic view: the paper's T_V (rotation) and r_V (pixel size, mm), eqs. 1-4.
// rotation's rows are the world directions of view space u (screen right), v (screen down)
// and w (into the screen, away from the viewer): q = R (x - c) / r_V + c_V.
struct View {
  glm::dmat3 rotation{1.0};  // glm is column-major: rotation[col][row]
  double pixel_mm = 1.0;
  int width = 256;
  int height = 256;
  glm::dvec2 pan_px{0.0};  // shifts c_V (eq. 3), in pixels

  static constexpr int kMaxSize = 16384;

  // Anterior view of an LPS volume: looking along +y (posterior), patient's left (+x) on
  // screen right, superior (+z) up.
  static View anterior(int width, int height, double pixel_mm);

  // vtkCamera-style orbit about the focal point: azimuth about the view-up, then elevation
  // about the camera's right axis, then roll about the direction of projection (degrees).
  View orbited(double azimuth_deg, double elevation_deg, double roll_deg = 0.0) const;

  glm::dvec3 right() const;    // u axis in world
  glm::dvec3 down() const;     // v axis in world
  glm::dvec3 forward() const;  // w axis in world (direction of projection)

  // Throws bsr::Error: non-finite or singular rotation, a reflection, a matrix that is not
  // a rotation within 1e-3, pixel size <= 0 or not finite, size 0 or over kMaxSize.
  void validate() const;
};

// Nearest rotation by polar decomposition (not Gram-Schmidt, which favours the first axis);
// used to undo drift in composed rotations. Throws bsr::Error if m is singular.
glm::dmat3 orthonormalize(const glm::dmat3& m);

// Largest |M^T M - I| entry: how far m is from orthonormal.
double orthogonality_error(const glm::dmat3& m);

}  // namespace bsr
