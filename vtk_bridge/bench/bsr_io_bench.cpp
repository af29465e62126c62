// Google Benchmark on the real data in ../shared/data (skipped where absent): loading,
// dragging the plane widget over the frog with BSR (the viewer issue's 60 frames per second
// at 512x512), and an opacity change on the frog (recomposite).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "bsr/renderer.hpp"
#include "bsr_io/scene_loader.hpp"
#include "bsr_io/volume_loader.hpp"
#include "frog_scene.hpp"
#include "new_view_loop.hpp"

namespace {

void BM_Load(benchmark::State& state, const char* relative) {
  const std::filesystem::path path = std::filesystem::path(BSR_SHARED_DATA_DIR) / relative;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared/data is absent");
    return;
  }
  for (auto _ : state) {
    const auto v = bsr::io::load_volume(path.string());
    benchmark::DoNotOptimize(v.volume.labels.data());
  }
  state.SetLabel(relative);
}

using bsr::bench::frog;

// A renderer on the frog with the benchmark's output side (range 0) and threads (range 1),
// viewed from 30/10 degrees; null, and the benchmark skipped, where the frog is absent.
std::unique_ptr<bsr::Renderer> frog_renderer(benchmark::State& state) {
  const bsr::io::LoadedScene* scene = frog();
  if (scene == nullptr) {
    state.SkipWithError("../shared/data is absent");
    return nullptr;
  }
  const int size = static_cast<int>(state.range(0));
  bsr::RendererOptions options;
  options.threads = static_cast<int>(state.range(1));
  auto r = std::make_unique<bsr::Renderer>(scene->volume, scene->substances, options);
  const bsr::Volume& v = *scene->volume;
  r->set_view(bsr::View::anterior(size, size, 2.0 * v.bounding_radius_mm() / size).orbited(30, 10));
  return r;
}

// Stage 1 on the frog (label-only, 500 x 470 x 136 voxels; its 15 named tissues and stray
// labels give 25 substances with surface voxels): a fresh
// renderer's surface voxels, normals and curvatures, timed by the renderer's own stage clock.
void BM_FrogSurfaceDetermination(benchmark::State& state) {
  const bsr::io::LoadedScene* scene = frog();
  if (scene == nullptr) {
    state.SkipWithError("../shared/data is absent");
    return;
  }
  bsr::RendererOptions options;
  options.threads = static_cast<int>(state.range(0));
  std::size_t voxels = 0;
  for (auto _ : state) {
    bsr::Renderer r(scene->volume, scene->substances, options);
    voxels = bsr::bench::surface_voxels(r);  // runs stage 1 for every substance
    state.SetIterationTime(r.stats()[bsr::Stage::Surfaces].last_ms / 1000.0);
  }
  state.counters["surface_Mvox"] = static_cast<double>(voxels) / 1e6;
  state.SetLabel("frog, " + std::to_string(state.range(0)) + " threads");
}

// An opacity change of the frog's first substance, toggled each frame: compositing only.
void BM_FrogRecomposite(benchmark::State& state) {
  const std::unique_ptr<bsr::Renderer> renderer = frog_renderer(state);
  if (!renderer) return;
  bsr::Renderer& r = *renderer;
  r.render();
  bsr::Substance first = r.substances()[0];
  int i = 0;
  const auto shaded = r.stats()[bsr::Stage::Shading].runs;
  for (auto _ : state) {
    first.opacity = (++i % 2) ? 0.5f : 1.0f;
    r.set_substance(0, first);
    benchmark::DoNotOptimize(r.render().rgba.data());
  }
  if (r.stats()[bsr::Stage::Shading].runs != shaded) {
    state.SkipWithError("an opacity change re-ran the shading");
  }
  state.SetLabel("frog " + std::to_string(state.range(0)) + "x" + std::to_string(state.range(0)) +
                 ", " + std::to_string(state.range(1)) + " threads");
}

// A new view of the frog: a 1 degree turn a frame, orbiting to and fro over 40 degrees as a
// drag does (new_view_loop.hpp); ms_per_Mvox is the figure the speed targets bound.
void BM_FrogNewView(benchmark::State& state) {
  const std::unique_ptr<bsr::Renderer> renderer = frog_renderer(state);
  if (!renderer) return;
  bsr::bench::orbit_new_views(state, *renderer, [] {});
  state.SetLabel("frog " + std::to_string(state.range(0)) + "x" + std::to_string(state.range(0)) +
                 ", " + std::to_string(state.range(1)) + " threads");
}

// A plane drag: the widget moves 1 mm each frame (as a mouse drag does), BSR re-runs its clip,
// what shows behind it and compositing only; items per second is frames per second.
void BM_FrogPlaneDrag(benchmark::State& state) {
  const std::unique_ptr<bsr::Renderer> renderer = frog_renderer(state);
  if (!renderer) return;
  bsr::Renderer& r = *renderer;
  const bsr::Volume& v = r.volume();
  const glm::dvec3 c = v.center_world();
  const double h = v.bounding_radius_mm();
  auto plane_at = [&](double y) {
    return bsr::ClipPolygon::from_plane_widget(c + glm::dvec3(-h, y, -h), c + glm::dvec3(h, y, -h),
                                               c + glm::dvec3(-h, y, h));
  };
  r.set_clip(plane_at(0.0));
  r.render();                        // stages 1-4 run once, before the drag
  for (int k = -20; k <= 20; ++k) {  // one sweep: the cut's buffers grow to their largest
    r.set_clip(plane_at(k));
    r.render();
  }
  r.reset_stats();
  const auto projections = r.stats()[bsr::Stage::Projection].runs;
  double y = 0.0;
  for (auto _ : state) {
    y = y >= 20.0 ? -20.0 : y + 1.0;
    r.set_clip(plane_at(y));
    benchmark::DoNotOptimize(r.render().rgba.data());
  }
  if (r.stats()[bsr::Stage::Projection].runs != projections) {
    state.SkipWithError("a plane move re-ran the projection");
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["behind_cut_ms"] = r.stats()[bsr::Stage::BehindCut].total_ms / n;
  state.counters["composite_ms"] = r.stats()[bsr::Stage::Compositing].total_ms / n;
  state.counters["behind_voxels"] = static_cast<double>(r.stats().voxels_behind_cut) / n;
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("frog " + std::to_string(state.range(0)) + "x" + std::to_string(state.range(0)) +
                 ", " + std::to_string(state.range(1)) + " threads; items/s = frames/s");
}

}  // namespace

BENCHMARK(BM_FrogNewView)
    ->Args({512, 1})
    ->Args({512, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_FrogPlaneDrag)
    ->Args({512, 1})
    ->Args({512, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_FrogSurfaceDetermination)
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK(BM_FrogRecomposite)->Args({512, 1})->Args({512, 2})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Load, frog_seg_nrrd, "frog/frog.seg.nrrd")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Load, frog_vti, "frog/frog_labels.vti")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Load, head_mr_f32_gzip, "nrrd/head_mr_f32_gzip.nrrd")
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
