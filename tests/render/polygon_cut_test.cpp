// The paper's polygon cut in VTK's views: a ray (a fragment, for the surfaces) whose pixel
// centre lies inside the polygon's projection is cut by the plane, every other is not. So,
// pixel for pixel, a polygon-cut frame is the uncut frame outside the projection and the
// whole-plane frame inside it: the CPU ray cast casts the parts in separate passes
// (vtkBSRPrismRayCastMapper), the GPU ray cast and the surfaces test each fragment in their
// shaders (prism_cut.cpp). Flat identity colours and no cap, so the frames are exact.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

#include "bsr/clip_polygon.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "render/head_scene.hpp"
#include "render/vtk_methods.hpp"

namespace bsr::test {
namespace {

// Pixels whose centre lies within this many pixels of the projection's edges are left out:
// there the shaders' float arithmetic and the test's double may fall either side.
constexpr double kEdgeMarginPx = 0.5;
// The CPU mapper draws its image as a texture that mixes each pixel with a little of its
// neighbours' (measured: pixels up to 0.9 px outside the projection carried up to a tenth of
// the cut pixel beside them, in the uncut and cut frames alike: with this margin at 0, 24 to
// 94 pixels differ at each view, all within 0.9 px of an edge), so one pixel more there.
constexpr double kCpuTextureMarginPx = 1.0;

bool same_pixel(const Frame& a, const Frame& b, std::size_t p) {
  for (int k = 0; k < 4; ++k) {
    if (a.rgba[4 * p + k] != b.rgba[4 * p + k]) return false;
  }
  return true;
}

class PolygonCut : public ::testing::TestWithParam<vtk::VtkMethod> {};

TEST_P(PolygonCut, IsTheUncutFrameOutsideItsProjectionAndTheWholePlaneCutInside) {
  const auto& s = render_head();
  const int size = 200;
  const double pixel_mm = 2.0 * s.volume->bounding_radius_mm() / size;
  vtk::VtkViewOptions o;
  o.method = GetParam();
  o.identity_colours = true;
  vtk::VtkView view(s.volume, s.substances, o);
  const glm::dvec3 c = s.volume->center_world();
  // A 50 mm oblique square through the centre: far inside the head's section.
  ClipPolygon polygon = ClipPolygon::from_plane_widget(
      c + glm::dvec3(-25, -8, -25), c + glm::dvec3(25, 8, -25), c + glm::dvec3(-25, -8, 25));
  ClipPolygon whole = polygon;
  whole.extent = ClipExtent::WholePlane;
  const double margin =
      kEdgeMarginPx + (GetParam() == vtk::VtkMethod::RaycastCpu ? kCpuTextureMarginPx : 0.0);
  long inside_checked = 0, inside_cut = 0;
  for (const auto& [azimuth, elevation] : {std::array<double, 2>{25, 15}, {-50, -20}, {160, 30}}) {
    view.set_view(View::anterior(size, size, pixel_mm).orbited(azimuth, elevation));
    view.set_clip(std::nullopt);
    const Frame uncut = view.render_offscreen();
    view.set_clip(whole, false);
    const Frame cut = view.render_offscreen();
    view.set_clip(polygon, false);
    const Frame mixed = view.render_offscreen();
    // The polygon's projection, by the view's camera after its frame: display pixels,
    // bottom-up, so frame row y has its centre at height - y - 1/2.
    vtkRenderer* r = view.renderer();
    std::array<glm::dvec2, 4> q;
    for (std::size_t i = 0; i < 4; ++i) {
      const glm::dvec3& w = polygon.vertices[i];
      r->SetWorldPoint(w.x, w.y, w.z, 1.0);
      r->WorldToDisplay();
      const double* d = r->GetDisplayPoint();
      q[i] = glm::dvec2(d[0], d[1]);
    }
    double area2 = 0.0;
    for (std::size_t i = 0; i < 4; ++i)
      area2 += q[i].x * q[(i + 1) % 4].y - q[(i + 1) % 4].x * q[i].y;
    ASSERT_GT(std::abs(area2), 200.0) << "the square must face the camera";
    // Signed distance (pixels) of a point inside the projection from its nearest edge.
    const auto depth = [&](glm::dvec2 p) {
      double d = 1e30;
      for (std::size_t i = 0; i < 4; ++i) {
        const glm::dvec2 e = q[(i + 1) % 4] - q[i];
        const double cross = e.x * (p.y - q[i].y) - e.y * (p.x - q[i].x);
        d = std::min(d, (area2 > 0 ? cross : -cross) / glm::length(e));
      }
      return d;
    };
    long outside_differ = 0, inside_differ = 0, outside = 0, inside = 0, opened = 0;
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const auto p = static_cast<std::size_t>(y) * size + static_cast<std::size_t>(x);
        const double d = depth(glm::dvec2(x + 0.5, size - y - 0.5));
        if (d > margin) {
          ++inside;
          inside_differ += same_pixel(mixed, cut, p) ? 0 : 1;
          opened += same_pixel(uncut, cut, p) ? 0 : 1;
        } else if (d < -margin) {
          ++outside;
          outside_differ += same_pixel(mixed, uncut, p) ? 0 : 1;
        }
      }
    }
    std::printf(
        "%s at %g,%g: inside the projection %ld px (%ld opened by the cut), %ld differ "
        "from the whole-plane cut; outside %ld px, %ld differ from the uncut frame\n",
        vtk::to_string(GetParam()), azimuth, elevation, inside, opened, inside_differ, outside,
        outside_differ);
    EXPECT_EQ(inside_differ, 0);
    EXPECT_EQ(outside_differ, 0);
    inside_checked += inside;
    inside_cut += opened;
  }
  // The cut must have changed the inside, or the test shows nothing.
  EXPECT_GT(inside_cut, inside_checked / 4);
}

INSTANTIATE_TEST_SUITE_P(Methods, PolygonCut, every_vtk_method(), vtk_method_name);

}  // namespace
}  // namespace bsr::test
