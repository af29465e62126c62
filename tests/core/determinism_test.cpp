// Output is bit-identical for any thread count.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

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

// A frame whose substances are split into tasks (a dominant substance, or fewer substances
// than threads: run_view_stages in renderer.cpp) splats each in bands of rows that skip the
// runs of records missing them (splat_stage.cpp). One thread runs one band of every row.
TEST(Determinism, SplitSubstancesGiveBitIdenticalFrames) {
  const Scene scene = make_scene(96, 112, 104, glm::dvec3(0.9, 0.9, 1.8));
  std::vector<std::unique_ptr<Renderer>> renderers;
  for (const int threads : {1, 2, 3}) {
    RendererOptions options;
    options.threads = threads;
    renderers.push_back(std::make_unique<Renderer>(scene.volume, scene.substances, options));
  }
  std::mt19937_64 rng(7);
  for (int i = 0; i < 8; ++i) {
    // Skin and lesion (skin dominant), then skin alone, then skull and csf.
    for (auto& r : renderers) {
      for (std::size_t s = 0; s < r->substances().size(); ++s) {
        Substance sub = r->substances()[s];
        const std::string& n = sub.name;
        sub.visible = i < 3   ? (n == "skin" || n == "lesion")
                      : i < 6 ? n == "skin"
                              : (n == "skull" || n == "csf");
        r->set_substance(s, sub);
      }
    }
    View v = View::anterior(200, 160, 0.6);
    v.rotation = random_rotation(rng);
    for (auto& r : renderers) r->set_view(v);
    const Frame& first = renderers[0]->render();
    for (std::size_t k = 1; k < renderers.size(); ++k) {
      SCOPED_TRACE("threads " + std::to_string(k + 1) + ", view " + std::to_string(i));
      expect_same_bits(first, renderers[k]->render());
    }
  }
}

}  // namespace
}  // namespace bsr::test
