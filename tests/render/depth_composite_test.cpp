// vtkBSRImageActor writes BSR's depth: a polygon behind a BSR surface is hidden, one in front
// of it is drawn, and where BSR shows no substance the polygon shows through.
#include <gtest/gtest.h>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkPlaneSource.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <array>
#include <cstdlib>

#include "bsr/renderer.hpp"
#include "bsr_phantom/phantom.hpp"
#include "bsr_vtk/camera_sync.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/offscreen_window.hpp"
#include "vtkBSRImageActor.h"

namespace bsr::test {
namespace {

constexpr int kSize = 160;

struct Scene {
  phantom::Scene scene;
  std::shared_ptr<Renderer> bsr;
  View view;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene out;
    const std::int64_t dims[3] = {90, 110, 100};
    out.scene = phantom::make_head_scene(dims, glm::dvec3(2.0));
    out.view = View::anterior(kSize, kSize, 2.0 * out.scene.volume->bounding_radius_mm() / kSize)
                   .orbited(25.0, 10.0);
    out.bsr = std::make_shared<Renderer>(out.scene.volume, out.scene.substances);
    return out;
  }();
  return s;
}

struct Rendered {
  std::vector<std::array<unsigned char, 3>> pixels;  // top row first, RGB
  Frame frame;                                       // the BSR frame the actor drew
};

// Renders BSR (the actor renders it from the camera) with a green square facing the camera
// at view depth w (mm from the plane through the volume's centre), 1.2 bounding radii wide.
Rendered render_with_square(double w) {
  const Scene& s = scene();
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(0, 0, 0);
  vtk::apply_view(renderer->GetActiveCamera(), *s.scene.volume, s.view);
  auto bsr_actor = vtkSmartPointer<vtkBSRImageActor>::New();
  bsr_actor->SetBsrRenderer(s.bsr);
  renderer->AddViewProp(bsr_actor);

  const double half = 0.6 * s.scene.volume->bounding_radius_mm();
  const glm::dvec3 c = s.scene.volume->center_world() + w * s.view.forward();
  const glm::dvec3 o = c - half * s.view.right() + half * s.view.down();
  const glm::dvec3 p1 = c + half * s.view.right() + half * s.view.down();
  const glm::dvec3 p2 = c - half * s.view.right() - half * s.view.down();
  auto plane = vtkSmartPointer<vtkPlaneSource>::New();
  plane->SetOrigin(o.x, o.y, o.z);
  plane->SetPoint1(p1.x, p1.y, p1.z);
  plane->SetPoint2(p2.x, p2.y, p2.z);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(plane->GetOutputPort());
  auto square = vtkSmartPointer<vtkActor>::New();
  square->SetMapper(mapper);
  square->GetProperty()->SetColor(0, 1, 0);
  square->GetProperty()->LightingOff();
  renderer->AddActor(square);

  auto window = vtk::new_offscreen_window("DepthComposite");
  window->SetMultiSamples(0);
  window->SetSize(kSize, kSize);
  window->AddRenderer(renderer);
  window->Render();
  const Frame f = vtk::read_window(window);
  Rendered out;
  out.pixels.resize(f.pixel_count());
  for (std::size_t i = 0; i < f.pixel_count(); ++i) {
    out.pixels[i] = {f.rgba[4 * i], f.rgba[4 * i + 1], f.rgba[4 * i + 2]};
  }
  EXPECT_TRUE(bsr_actor->GetFrame() != nullptr);
  if (bsr_actor->GetFrame()) out.frame = *bsr_actor->GetFrame();
  return out;
}

bool green(const std::array<unsigned char, 3>& p) { return p[0] == 0 && p[1] == 255 && p[2] == 0; }

TEST(DepthComposite, PolygonBehindABsrSurfaceIsHiddenInFrontIsDrawn) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "needs an X display (xvfb-run)";
  const double radius = scene().scene.volume->bounding_radius_mm();
  // Through the volume's centre the square is behind most of the head's surface and in front
  // of the top of the skull (seen from above at this elevation): each pixel must follow its
  // own depth. Before the bounding sphere it is in front of everything.
  const Rendered middle_render = render_with_square(0.0);
  const Rendered front_render = render_with_square(-(radius + 5.0));
  const auto& middle = middle_render.pixels;
  const auto& front = front_render.pixels;
  // The actor took its view from the camera apply_view placed: BSR's own view, to the pixel.
  const Frame& frame = middle_render.frame;
  ASSERT_EQ(frame.width, kSize);
  ASSERT_EQ(frame.height, kSize);
  std::size_t behind_bsr = 0, hidden = 0, before_bsr = 0, shown = 0, drawn = 0, square_px = 0;
  std::size_t empty = 0, shows_through = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * kSize + x;
      // The square covers the middle 60 % of the frame (1.2 radii of 2 across); stay a pixel
      // inside its edges.
      const bool in_square = std::abs(x + 0.5 - kSize / 2.0) < 0.3 * kSize - 1 &&
                             std::abs(y + 0.5 - kSize / 2.0) < 0.3 * kSize - 1;
      if (!in_square) continue;
      ++square_px;
      drawn += green(front[i]) ? 1 : 0;
      const float d = frame.depth_mm[i];
      if (frame.substance[i] == Frame::kNoSubstance) {
        ++empty;
        shows_through += green(middle[i]) ? 1 : 0;
      } else if (d < -0.5f) {  // BSR surface in front of the square (half a mm from a tie)
        ++behind_bsr;
        hidden += middle[i][0] == frame.rgba[4 * i] && middle[i][1] == frame.rgba[4 * i + 1] &&
                          middle[i][2] == frame.rgba[4 * i + 2]
                      ? 1
                      : 0;
      } else if (d > 0.5f) {
        ++before_bsr;
        shown += green(middle[i]) ? 1 : 0;
      }
    }
  }
  ASSERT_GT(behind_bsr, square_px / 2) << "the head should fill most of the square";
  ASSERT_GT(before_bsr, 10u) << "some of the head should lie behind the square";
  EXPECT_EQ(hidden, behind_bsr) << "square pixels behind a BSR surface drawn over it";
  EXPECT_EQ(shown, before_bsr) << "square pixels in front of a BSR surface hidden";
  EXPECT_EQ(drawn, square_px) << "square pixels in front of everything not drawn";
  EXPECT_EQ(shows_through, empty) << "no-substance pixels hid the square";
}

}  // namespace
}  // namespace bsr::test
