// One side of bsr_core/bench/ab.sh's in-process comparison: compiled once per variant of the
// library with -Dbsr=bsr_a or -Dbsr=bsr_b, so that both link into one program. Uses only the
// public API.
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bsr/renderer.hpp"
#include "bsr_phantom/phantom.hpp"

namespace bsr {

struct AbScene {
  phantom::Scene scene;
  std::unique_ptr<Renderer> renderer;
  View view;
  double angle = 0.0;
  int step = 0;
};

// The new-view benchmark's scene (bsr_core_bench's BM_NewView/0/512): the 256^3 phantom at
// 1/1/1 mm, 512x512 output, the fitted 30/20 degree view. With BSR_AB_SCENE=cortex, the
// gyrified cortex at 160^3 and 320x320 (BM_NewView/2/320): two substances. With
// BSR_AB_SCENE=skin, the head with only its skin, eyes and lesion visible: three substances,
// one of them 97.6 % of the surface voxels.
namespace {
std::string scene_choice() {
  const char* which = std::getenv("BSR_AB_SCENE");
  return which != nullptr ? which : "";
}
}  // namespace

const char* ab_scene() {
  const std::string which = scene_choice();
  return which == "cortex" ? "160^3 gyrified cortex, 320x320"
         : which == "skin" ? "256^3 phantom with skin, eyes and lesion visible, 512x512"
                           : "256^3 phantom, 512x512";
}

void* ab_make(int threads) {
  auto* s = new AbScene;
  const std::string which = scene_choice();
  const bool cortex = which == "cortex";
  const bool skin = which == "skin";
  const std::int64_t head_dims[3] = {256, 256, 256}, cortex_dims[3] = {160, 160, 160};
  s->scene = cortex ? phantom::make_cortex_scene(cortex_dims, glm::dvec3(1.0))
                    : phantom::make_head_scene(head_dims, glm::dvec3(1.0));
  const int side = cortex ? 320 : 512;
  RendererOptions options;
  options.threads = threads;
  s->renderer = std::make_unique<Renderer>(s->scene.volume, s->scene.substances, options);
  if (skin) {
    for (std::size_t i = 0; i < s->renderer->substances().size(); ++i) {
      Substance sub = s->renderer->substances()[i];
      sub.visible = sub.name == "skin" || sub.name == "eyes" || sub.name == "lesion";
      s->renderer->set_substance(i, sub);
    }
  }
  s->view = View::anterior(side, side, 2.0 * s->scene.volume->bounding_radius_mm() / side)
                .orbited(30, 20);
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

// Renders `frames` frames of one kind: mode 0 new views, each 1 degree on; 1 recomposites
// after an opacity change (bsr_core_bench's BM_Recomposite); 2 clip moves, a coronal plane
// sweeping through the head (BM_ClipMove). out: per frame, the wall time of render(), then
// projection, splatting, shading and compositing, in ms. *hash: of every frame's colour, depth,
// substance and voxel buffers (outside the timed calls), so that the two variants' frames can
// be compared.
void ab_run(void* scene, int mode, int frames, double* out, std::uint64_t* hash) {
  auto* s = static_cast<AbScene*>(scene);
  s->renderer->reset_stats();
  double wall = 0.0;
  for (int i = 0; i < frames; ++i) {
    if (mode == 0) {
      s->angle += 1.0;
      s->renderer->set_view(s->view.orbited(s->angle, 0.0));
    } else if (mode == 1) {
      Substance skin = s->renderer->substances()[0];
      skin.opacity = (++s->step % 2) ? 0.5f : 0.8f;
      s->renderer->set_substance(0, skin);
    } else {
      const glm::dvec3 c = s->renderer->volume().center_world();
      const double e = s->renderer->volume().bounding_radius_mm();
      const double y = c.y - 20.0 + (++s->step % 40);
      s->renderer->set_clip(ClipPolygon::from_plane_widget(
          {c.x - e, y, c.z - e}, {c.x + e, y, c.z - e}, {c.x - e, y, c.z + e}));
    }
    const auto t0 = std::chrono::steady_clock::now();
    const Frame& f = s->renderer->render();
    wall +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    *hash = fold(f.voxel, fold(f.substance, fold(f.depth_mm, fold(f.rgba, *hash))));
  }
  const Stats& st = s->renderer->stats();
  out[0] = wall / frames;
  out[1] = st[Stage::Projection].total_ms / frames;
  out[2] = st[Stage::Splatting].total_ms / frames;
  out[3] = st[Stage::Shading].total_ms / frames;
  out[4] = st[Stage::Compositing].total_ms / frames;
}

void ab_free(void* scene) { delete static_cast<AbScene*>(scene); }

}  // namespace bsr
