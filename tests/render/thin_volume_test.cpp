// A volume one voxel thick along an axis (a single slice): BSR draws its voxels' boxes, the
// surfaces their contour, but VTK's ray casts span the voxel centres, so they have no depth to
// sample and draw nothing. The views' captions say so (VtkView::notes), rather than leave an
// empty pane to be read as "nothing there".
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "bsr/renderer.hpp"
#include "bsr_vtk/vtk_view.hpp"

namespace bsr::test {
namespace {

std::size_t covered(const Frame& f) {
  std::size_t n = 0;
  for (std::size_t p = 0; p < f.pixel_count(); ++p) n += f.substance[p] >= 0 ? 1 : 0;
  return n;
}

TEST(ThinVolumes, ASingleSliceIsNotedWhereTheRayCastsCannotShowIt) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "needs an X display (xvfb-run)";
  auto v = std::make_shared<Volume>();
  v->dims[0] = v->dims[1] = 64;
  v->dims[2] = 1;
  v->spacing = glm::dvec3(1.0, 1.0, 3.0);
  v->labels.assign(64 * 64, 0);
  for (int j = 0; j < 64; ++j) {
    for (int i = 0; i < 64; ++i) {
      if ((i - 32) * (i - 32) + (j - 32) * (j - 32) < 400) v->labels[i + 64 * j] = 1;
    }
  }
  Substance disc;
  disc.name = "disc";
  disc.label = 1;
  const View view = View::anterior(128, 128, 0.6).orbited(30, 20);
  Renderer bsr(v, {disc});
  bsr.set_view(view);
  const std::size_t bsr_pixels = covered(bsr.render());
  EXPECT_GT(bsr_pixels, 1000u);
  for (auto method :
       {vtk::VtkMethod::RaycastCpu, vtk::VtkMethod::RaycastGpu, vtk::VtkMethod::Surface}) {
    vtk::VtkViewOptions o;
    o.method = method;
    o.identity_colours = true;
    vtk::VtkView vtk_view(v, {disc}, o);
    vtk_view.set_view(view);
    const std::size_t pixels = covered(vtk_view.render_offscreen());
    const bool noted = vtk_view.notes().find("one voxel thick") != std::string::npos;
    std::printf("%s: %zu px of BSR's %zu, noted %d\n", vtk::to_string(method), pixels, bsr_pixels,
                noted ? 1 : 0);
    if (method == vtk::VtkMethod::Surface) {
      EXPECT_GT(pixels, bsr_pixels / 2);
      EXPECT_FALSE(noted);
    } else {
      // What the note is for: if the ray cast drew the slice, the note would be wrong.
      EXPECT_LT(pixels, bsr_pixels / 10);
      EXPECT_TRUE(noted);
    }
  }
}

}  // namespace
}  // namespace bsr::test
