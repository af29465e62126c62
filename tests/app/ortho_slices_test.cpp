// The orthogonal slices' geometry (app/src/model/ortho_slices.hpp): each slice lies in its
// world plane through the crosshair, over the whole volume, laid out as radiology displays
// it; a step is one of the grid's slices; letters, coordinates and scale bars. (The model's
// crosshair and layout are tested in scene_model_test.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "model/ortho_slices.hpp"
#include "model/scene_model.hpp"

namespace bsr::app {
namespace {

Volume grid(const glm::dmat3& direction, const glm::dvec3& spacing) {
  Volume v;
  v.dims[0] = 10;
  v.dims[1] = 20;
  v.dims[2] = 5;
  v.spacing = spacing;
  v.origin = {-7.0, 3.0, 11.0};
  v.direction = direction;
  v.labels.assign(static_cast<std::size_t>(v.voxel_count()), 1);
  return v;
}

TEST(OrthoSlices, EachLiesInItsWorldPlaneThroughThePointOverTheWholeVolume) {
  const Volume v = grid(glm::dmat3(1.0), {1.0, 0.5, 3.0});
  const WorldBox b = world_box(v);
  // Voxel boxes: centres from the origin to origin + (dims - 1) * spacing, half a voxel more.
  EXPECT_EQ(b.lo, glm::dvec3(-7.5, 2.75, 9.5));
  EXPECT_EQ(b.hi, glm::dvec3(2.5, 12.75, 24.5));
  const glm::dvec3 at(-1.0, 5.0, 17.0);
  for (int a = 0; a < kSliceAxisCount; ++a) {
    const auto axis = static_cast<SliceAxis>(a);
    const PlaneRect r = ortho_slice(v, axis, at);
    const glm::dvec3 n = slice_normal(axis);
    // Every corner on the plane through `at`, the rectangle spanning the box across it.
    for (const glm::dvec3& p : {r.origin, r.point1, r.point2, r.point1 + r.point2 - r.origin}) {
      EXPECT_DOUBLE_EQ(glm::dot(p - at, n), 0.0) << to_string(axis);
      for (int k = 0; k < 3; ++k) {
        if (n[k] != 0.0) continue;
        EXPECT_TRUE(p[k] == b.lo[k] || p[k] == b.hi[k]) << to_string(axis);
      }
    }
    EXPECT_GT(glm::length(glm::cross(r.point1 - r.origin, r.point2 - r.origin)), 0.0);
    // Coordinates and back.
    const glm::dvec3 q = rect_point(r, 0.25, 0.75);
    const glm::dvec3 c = rect_coordinates(r, q + 2.0 * n);
    EXPECT_NEAR(c.x, 0.25, 1e-12);
    EXPECT_NEAR(c.y, 0.75, 1e-12);
    EXPECT_NEAR(std::abs(c.z), 2.0, 1e-12);
  }
  // Radiology's layout: the letters each edge faces.
  const auto letters = [&](SliceAxis axis) { return edge_letters(ortho_slice(v, axis, at)); };
  const EdgeLetters ax = letters(SliceAxis::Axial);
  EXPECT_EQ(ax.left + ax.right + ax.top + ax.bottom, "RLAP");  // from the feet, anterior up
  const EdgeLetters co = letters(SliceAxis::Coronal);
  EXPECT_EQ(co.left + co.right + co.top + co.bottom, "RLSI");  // from the front
  const EdgeLetters sa = letters(SliceAxis::Sagittal);
  EXPECT_EQ(sa.left + sa.right + sa.top + sa.bottom, "APSI");  // from the left, anterior left
  // A step is one of the grid's slices.
  EXPECT_DOUBLE_EQ(slice_step_mm(v, SliceAxis::Axial), 3.0);
  EXPECT_DOUBLE_EQ(slice_step_mm(v, SliceAxis::Coronal), 0.5);
  EXPECT_DOUBLE_EQ(slice_step_mm(v, SliceAxis::Sagittal), 1.0);
}

TEST(OrthoSlices, AnObliqueGridIsResliced) {
  // The grid turned 30 degrees about z: the box holds every corner, an axial step is still
  // the k spacing, and a sagittal one the closer of i's and j's slices along x.
  const glm::dmat3 turn(glm::rotate(glm::dmat4(1.0), glm::radians(30.0), glm::dvec3(0, 0, 1)));
  const Volume v = grid(turn, {1.0, 0.5, 3.0});
  const WorldBox b = world_box(v);
  for (int c = 0; c < 8; ++c) {
    glm::dvec3 ijk;
    for (int a = 0; a < 3; ++a) ijk[a] = (c >> a) & 1 ? static_cast<double>(v.dims[a]) - 0.5 : -0.5;
    const glm::dvec3 p = v.index_to_world(ijk);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(p[k], b.lo[k] - 1e-9);
      EXPECT_LE(p[k], b.hi[k] + 1e-9);
    }
  }
  EXPECT_NEAR(slice_step_mm(v, SliceAxis::Axial), 3.0, 1e-12);
  EXPECT_NEAR(slice_step_mm(v, SliceAxis::Sagittal),
              std::min(1.0 / std::cos(glm::radians(30.0)), 0.5 / std::sin(glm::radians(30.0))),
              1e-12);
  // An oblique rectangle's letters: its right edge faces left and anterior.
  PlaneRect r;
  r.origin = {0, 0, 0};
  r.point1 = {10, -8, 0};  // L and A
  r.point2 = {0, 0, 10};
  const EdgeLetters l = edge_letters(r);
  EXPECT_EQ(l.right, "LA");
  EXPECT_EQ(l.left, "RP");
  EXPECT_EQ(l.top, "S");
  r.point1 = {10, -2, 0};  // A by a fifth of it: one letter
  EXPECT_EQ(edge_letters(r).right, "L");
}

TEST(OrthoSlices, ScaleBarsAreOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_EQ(scale_bar_mm(45.0), 20.0);
  EXPECT_EQ(scale_bar_mm(50.0), 50.0);
  EXPECT_EQ(scale_bar_mm(99.0), 50.0);
  EXPECT_EQ(scale_bar_mm(100.0), 100.0);
  EXPECT_EQ(scale_bar_mm(1.5), 1.0);
  EXPECT_NEAR(*scale_bar_mm(0.7), 0.5, 1e-15);
  EXPECT_FALSE(scale_bar_mm(0.0));
  EXPECT_FALSE(scale_bar_mm(-3.0));
  EXPECT_FALSE(scale_bar_mm(std::numeric_limits<double>::infinity()));
}

}  // namespace
}  // namespace bsr::app
