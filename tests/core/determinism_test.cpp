// Output is bit-identical for any thread count.
#include <gtest/gtest.h>

#include "frame_bits.hpp"
#include "scene.hpp"

namespace bsr::test {
namespace {

TEST(Determinism, OneAndTwoThreadsGiveBitIdenticalFrames) {
  phantom::RasterOptions ro;
  ro.noise_fraction = 0.02;  // noisy normals make ties and near-ties frequent
  const Scene scene = make_scene(96, 112, 104, glm::dvec3(0.9, 0.9, 1.8), ro);
  RendererOptions one, two;
  one.threads = 1;
  two.threads = 2;
  Renderer r1(scene.volume, scene.substances, one);
  Renderer r2(scene.volume, scene.substances, two);
  std::mt19937_64 rng(99);
  const glm::dvec3 c = scene.volume->center_world();
  for (int i = 0; i < 12; ++i) {
    View v = View::anterior(200, 160, 0.6);
    v.rotation = random_rotation(rng);
    r1.set_view(v);
    r2.set_view(v);
    if (i % 3 == 0) {
      const auto clip = ClipPolygon::from_plane_widget(c + glm::dvec3(-70, -5.0 * i, -70),
                                                       c + glm::dvec3(70, -5.0 * i, -70),
                                                       c + glm::dvec3(-70, -5.0 * i, 70));
      r1.set_clip(clip);
      r2.set_clip(clip);
    }
    expect_same_bits(r1.render(), r2.render());
  }
}

}  // namespace
}  // namespace bsr::test
