// Views: the orbit matches vtkCamera's, and re-orthonormalisation undoes drift.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "scene.hpp"

namespace bsr::test {
namespace {

// vtkCamera (VTK 9.1) at position (0,-1,0), focal point 0, view-up +z, after Azimuth(30),
// Elevation(20), Roll(15), OrthogonalizeViewUp(): the rows of GetViewTransformMatrix() are the
// camera's right, up and toward-camera axes. Printed by
//   /usr/bin/python3 -c "import vtk; c=vtk.vtkCamera(); c.SetPosition(0,-1,0); ..."
// The viewer's views share one camera with VTK's, so BSR must orbit identically.
TEST(View, OrbitMatchesVtkCamera) {
  const View v = View::anterior(64, 64, 1.0).orbited(30, 20, 15);
  const glm::dvec3 right(0.880777, 0.406301, -0.243210);
  const glm::dvec3 up(0.058961, 0.415515, 0.907673);
  const glm::dvec3 to_camera(0.469846, -0.813798, 0.342020);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(v.right()[k], right[k], 1e-6);
    EXPECT_NEAR(-v.down()[k], up[k], 1e-6);
    EXPECT_NEAR(-v.forward()[k], to_camera[k], 1e-6);
  }
  EXPECT_LT(orthogonality_error(v.rotation), 1e-12);
}

TEST(View, PolarOrthonormalisationUndoesDrift) {
  // A million small rotations composed in double drift off orthonormal; the polar factor
  // brings the product back to a rotation without favouring any axis.
  glm::dmat3 m(1.0);
  for (int i = 0; i < 1000000; ++i) {
    const glm::dmat3 step = View::anterior(8, 8, 1.0).orbited(1e-3 * (i % 7), 1e-3, 0).rotation;
    m = step * m;
  }
  const double drift = orthogonality_error(m);
  const glm::dmat3 fixed = orthonormalize(m);
  std::printf("orthogonality error after 1e6 compositions: %.2e, after polar: %.2e\n", drift,
              orthogonality_error(fixed));
  EXPECT_LT(orthogonality_error(fixed), 1e-12);
  EXPECT_GT(glm::determinant(fixed), 0.0);
  // The polar factor is the nearest rotation: it moves m by no more than m is off.
  double moved = 0.0;
  for (int c = 0; c < 3; ++c) moved = std::max(moved, glm::length(fixed[c] - m[c]));
  EXPECT_LT(moved, 10.0 * drift + 1e-12);
}

}  // namespace
}  // namespace bsr::test
