// One side of bsr_core/bench/ab.sh's in-process comparison: compiled once per variant of the
// library with -Dbsr=bsr_a or -Dbsr=bsr_b, so that both link into one program. Uses only the
// public API.
#include <cstdint>
#include <memory>
#include <vector>

#include "bsr/phantom.hpp"
#include "bsr/renderer.hpp"

namespace bsr {

struct AbScene {
  phantom::Scene scene;
  std::unique_ptr<Renderer> renderer;
  View view;
  double angle = 0.0;
};

// The new-view benchmark's scene (bsr_core_bench's BM_NewView/0/512): the 256^3 phantom at
// 1/1/1 mm, 512x512 output, the fitted 30/20 degree view.
void* ab_make(int threads) {
  auto* s = new AbScene;
  const std::int64_t dims[3] = {256, 256, 256};
  s->scene = phantom::make_head_scene(dims, glm::dvec3(1.0));
  RendererOptions options;
  options.threads = threads;
  s->renderer = std::make_unique<Renderer>(s->scene.volume, s->scene.substances, options);
  s->view =
      View::anterior(512, 512, 2.0 * s->scene.volume->bounding_radius_mm() / 512).orbited(30, 20);
  s->renderer->set_view(s->view);
  s->renderer->render();
  return s;
}

// FNV-1a over a buffer's bytes, folded into h.
template <typename T>
std::uint64_t fold(const std::vector<T>& v, std::uint64_t h) {
  const auto* b = reinterpret_cast<const unsigned char*>(v.data());
  for (std::size_t i = 0; i < v.size() * sizeof(T); ++i) h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

// Renders `frames` new views, each 1 degree on; out: per frame, the stages' total, then
// projection, splatting, shading and compositing, in ms. *hash: of every frame's colour,
// depth, substance and voxel buffers (outside the timed stages), so that the two variants'
// frames can be compared.
void ab_run(void* scene, int frames, double* out, std::uint64_t* hash) {
  auto* s = static_cast<AbScene*>(scene);
  s->renderer->reset_stats();
  for (int i = 0; i < frames; ++i) {
    s->angle += 1.0;
    s->renderer->set_view(s->view.orbited(s->angle, 0.0));
    const Frame& f = s->renderer->render();
    *hash = fold(f.voxel, fold(f.substance, fold(f.depth_mm, fold(f.rgba, *hash))));
  }
  const Stats& st = s->renderer->stats();
  out[1] = st[Stage::Projection].total_ms / frames;
  out[2] = st[Stage::Splatting].total_ms / frames;
  out[3] = st[Stage::Shading].total_ms / frames;
  out[4] = st[Stage::Compositing].total_ms / frames;
  out[0] = out[1] + out[2] + out[3] + out[4];
}

void ab_free(void* scene) { delete static_cast<AbScene*>(scene); }

}  // namespace bsr
