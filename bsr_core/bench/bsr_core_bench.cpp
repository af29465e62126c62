// Google Benchmark of the BSR stages on the phantom: surface determination, new view,
// recomposite after an opacity change, and clip-polygon move.
//   bsr_core_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Arguments: dataset (0: the head at 256^3, 1/1/1 mm; 1: the head at 512x512x200, 0.7/0.7/2.0;
// 2: the gyrified cortex at 160^3, 1/1/1; surface determination only, 3: the head at
// 512x512x40, 0.7/0.7/5.0, thick slices whose normals take the ramp fit, and 4: the same
// labels without the intensity, whose sub-voxel offset is the mask's mean over a block of
// 7x7x3 voxels there, surface_stage.cpp), output side, threads.
// BM_SurfaceDeterminationLabels: the same surface voxels under 3 and under 365 labels.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <map>
#include <memory>

#include "bsr/renderer.hpp"
#include "bsr/threading.hpp"
#include "bsr_phantom/phantom.hpp"
#include "new_view_loop.hpp"

namespace {

const bsr::phantom::Scene& dataset(int which) {
  static std::map<int, bsr::phantom::Scene> cache;
  auto it = cache.find(which);
  if (it != cache.end()) return it->second;
  const std::int64_t dims[4][3] = {
      {256, 256, 256}, {512, 512, 200}, {160, 160, 160}, {512, 512, 40}};
  const glm::dvec3 spacing[4] = {glm::dvec3(1.0), glm::dvec3(0.7, 0.7, 2.0), glm::dvec3(1.0),
                                 glm::dvec3(0.7, 0.7, 5.0)};
  if (which == 4) {  // dataset 3's labels alone, as a segmentation file holds them
    bsr::phantom::Scene scene = dataset(3);
    auto labels_only = std::make_shared<bsr::Volume>(*scene.volume);
    labels_only->intensity.clear();
    labels_only->intensity_type = bsr::ScalarType::None;
    scene.volume = std::move(labels_only);
    return cache.emplace(which, std::move(scene)).first->second;
  }
  return cache
      .emplace(which, which == 2 ? bsr::phantom::make_cortex_scene(dims[which], spacing[which])
                                 : bsr::phantom::make_head_scene(dims[which], spacing[which]))
      .first->second;
}

const char* dataset_name(int which) {
  return which == 0   ? "256^3"
         : which == 1 ? "512x512x200"
         : which == 2 ? "cortex 160^3"
         : which == 3 ? "512x512x40 at 5 mm"
                      : "512x512x40 at 5 mm, label-only";
}

bsr::View fitted_view(const bsr::Volume& v, int side) {
  return bsr::View::anterior(side, side, 2.0 * v.bounding_radius_mm() / side).orbited(30, 20);
}

using bsr::bench::surface_voxels;

// A renderer on the benchmark's dataset and thread count, with one frame of the fitted
// view at the benchmark's output size already rendered.
std::unique_ptr<bsr::Renderer> prepared(const benchmark::State& state) {
  const auto& d = dataset(static_cast<int>(state.range(0)));
  bsr::RendererOptions opt;
  opt.threads = static_cast<int>(state.range(2));
  auto r = std::make_unique<bsr::Renderer>(d.volume, d.substances, opt);
  r->set_view(fitted_view(*d.volume, static_cast<int>(state.range(1))));
  r->render();
  return r;
}

// Minor page faults of the process so far (getrusage): a steady-state frame that reuses its
// buffers adds none.
long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

void report_faults(benchmark::State& state, long before) {
  state.counters["minor_faults_per_frame"] =
      static_cast<double>(minor_faults() - before) / static_cast<double>(state.iterations());
}

void label(benchmark::State& state, int which, int side) {
  state.SetLabel(std::string(dataset_name(which)) + " out " + std::to_string(side) + " threads " +
                 std::to_string(state.range(2)));
}

// Arguments: the dataset, the footprint (0 Surface, 1 Box: a Box renderer's stage 1 skips the
// curvatures only the Surface rim test reads), the threads.
void BM_SurfaceDetermination(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const auto& d = dataset(which);
  bsr::RendererOptions opt;
  opt.footprint = state.range(1) == 1 ? bsr::Footprint::Box : bsr::Footprint::Surface;
  opt.threads = static_cast<int>(state.range(2));
  std::size_t voxels = 0;
  for (auto _ : state) {
    bsr::Renderer r(d.volume, d.substances, opt);
    voxels = surface_voxels(r);  // runs stage 1 for every substance
    state.SetIterationTime(r.stats()[bsr::Stage::Surfaces].last_ms / 1000.0);
  }
  state.counters["surface_Mvox"] = static_cast<double>(voxels) / 1e6;
  label(state, which, 0);
}

// An atlas-like volume: 365 separate balls of radius 12 voxels on an 8x8x6 lattice of 26-
// voxel cells (1.05 M surface voxels), label-only. Ball b carries label 1 + b % labels, so
// every label count has exactly the same surface voxels (the balls never touch): what
// changes is only how many substances they are shared among.
const std::shared_ptr<const bsr::Volume>& balls_volume(int labels) {
  static std::map<int, std::shared_ptr<const bsr::Volume>> cache;
  auto& slot = cache[labels];
  if (slot) return slot;
  constexpr int kCell = 26, kRadius = 12, kBalls = 365;
  constexpr std::int64_t kDims[3] = {8 * kCell, 8 * kCell, 6 * kCell};
  auto v = std::make_shared<bsr::Volume>();
  for (int a = 0; a < 3; ++a) v->dims[a] = kDims[a];
  v->labels.assign(static_cast<std::size_t>(v->voxel_count()), 0);
  for (int b = 0; b < kBalls; ++b) {
    const int cx = (b % 8) * kCell + kCell / 2, cy = (b / 8 % 8) * kCell + kCell / 2,
              cz = (b / 64) * kCell + kCell / 2;
    const auto label = static_cast<std::uint16_t>(1 + b % labels);
    for (int z = cz - kRadius; z <= cz + kRadius; ++z) {
      for (int y = cy - kRadius; y <= cy + kRadius; ++y) {
        for (int x = cx - kRadius; x <= cx + kRadius; ++x) {
          const int dx = x - cx, dy = y - cy, dz = z - cz;
          if (dx * dx + dy * dy + dz * dz > kRadius * kRadius) continue;
          v->labels[static_cast<std::size_t>(x + kDims[0] * (y + kDims[1] * z))] = label;
        }
      }
    }
  }
  slot = std::move(v);
  return slot;
}

// Arguments: label count, threads. Stage 1 whole (surface voxels and every normal).
void BM_SurfaceDeterminationLabels(benchmark::State& state) {
  const int labels = static_cast<int>(state.range(0));
  const auto& volume = balls_volume(labels);
  std::vector<bsr::Substance> subs(static_cast<std::size_t>(labels));
  for (int i = 0; i < labels; ++i) {
    subs[static_cast<std::size_t>(i)].name = "ball " + std::to_string(i + 1);
    subs[static_cast<std::size_t>(i)].label = static_cast<std::uint16_t>(i + 1);
  }
  bsr::RendererOptions opt;
  opt.threads = static_cast<int>(state.range(1));
  std::size_t voxels = 0;
  for (auto _ : state) {
    bsr::Renderer r(volume, subs, opt);
    voxels = surface_voxels(r);
    state.SetIterationTime(r.stats()[bsr::Stage::Surfaces].last_ms / 1000.0);
  }
  state.counters["surface_Mvox"] = static_cast<double>(voxels) / 1e6;
  state.SetLabel(std::to_string(labels) + " labels out 0 threads " +
                 std::to_string(state.range(1)));
}

void BM_NewView(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const int side = static_cast<int>(state.range(1));
  const auto renderer = prepared(state);
  // A turn that runs on to new angles faults only where a rectangle outgrows its headroom
  // (measured once, with a turn that never came back, at about 0.05 faults a frame at
  // 1024x1024 over 10 s: not a figure this benchmark reproduces).
  long faults = 0;
  bsr::bench::orbit_new_views(state, *renderer, [&] { faults = minor_faults(); });
  report_faults(state, faults);
  label(state, which, side);
}

void BM_Recomposite(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const int side = static_cast<int>(state.range(1));
  const auto r = prepared(state);
  bsr::Substance skin = r->substances()[0];
  int i = 0;
  const long faults = minor_faults();
  for (auto _ : state) {
    skin.opacity = (++i % 2) ? 0.5f : 0.8f;  // only compositing runs
    r->set_substance(0, skin);
    benchmark::DoNotOptimize(r->render().rgba.data());
  }
  report_faults(state, faults);
  label(state, which, side);
}

// The plane's rectangle covers the head (a bounding radius each way), cutting inside its own
// projection (the paper's polygon) or the whole plane (the viewer's default, which rasterises
// the grid's projection instead: BM_ClipMoveWholePlane).
void clip_move(benchmark::State& state, bsr::ClipExtent extent) {
  const int which = static_cast<int>(state.range(0));
  const int side = static_cast<int>(state.range(1));
  const auto r = prepared(state);
  const glm::dvec3 c = r->volume().center_world();
  const double e = r->volume().bounding_radius_mm();
  int i = 0;
  const auto move = [&] {
    const double y = c.y - 20.0 + (++i % 40);  // a coronal plane sweeping through the head
    bsr::ClipPolygon clip = bsr::ClipPolygon::from_plane_widget(
        {c.x - e, y, c.z - e}, {c.x + e, y, c.z - e}, {c.x - e, y, c.z + e});
    clip.extent = extent;
    r->set_clip(clip);
    benchmark::DoNotOptimize(r->render().rgba.data());
  };
  // One sweep first: the buffers of the cut (the clip raster, stage 4b's layers) grow to the
  // sweep's largest; the steady state after it allocates nothing.
  for (int k = 0; k < 40; ++k) move();
  r->reset_stats();
  const long faults = minor_faults();
  for (auto _ : state) move();
  report_faults(state, faults);
  // Stage 4b (what shows behind the cut) and compositing (with the clip's scan conversion).
  const auto n = static_cast<double>(state.iterations());
  const bsr::Stats& st = r->stats();
  state.counters["behind_cut_ms"] = st[bsr::Stage::BehindCut].total_ms / n;
  state.counters["behind_cut_runs"] = static_cast<double>(st[bsr::Stage::BehindCut].runs) / n;
  state.counters["composite_ms"] = st[bsr::Stage::Compositing].total_ms / n;
  label(state, which, side);
}

void BM_ClipMove(benchmark::State& state) { clip_move(state, bsr::ClipExtent::Polygon); }
void BM_ClipMoveWholePlane(benchmark::State& state) {
  clip_move(state, bsr::ClipExtent::WholePlane);
}

void view_args(benchmark::internal::Benchmark* b) {
  for (int which : {0, 1}) {
    for (int side : {512, 1024}) {
      for (int threads : {1, 2}) b->Args({which, side, threads});
    }
  }
  // The cortex at 512, and at 320: there its 160^3 grid has the pixels per voxel of the
  // 256^3 head at 512 (the fitted view spans the grid's bounding sphere), so that the cost per
  // million surface voxels compares.
  for (int side : {320, 512}) {
    for (int threads : {1, 2}) b->Args({2, side, threads});
  }
}

}  // namespace

BENCHMARK(BM_SurfaceDetermination)
    ->Args({0, 0, 1})
    ->Args({0, 0, 2})
    ->Args({0, 1, 1})
    ->Args({0, 1, 2})
    ->Args({1, 0, 1})
    ->Args({1, 0, 2})
    ->Args({3, 0, 1})
    ->Args({3, 0, 2})
    ->Args({4, 0, 1})
    ->Args({4, 0, 2})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_SurfaceDeterminationLabels)
    ->Args({3, 1})
    ->Args({3, 2})
    ->Args({365, 1})
    ->Args({365, 2})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK(BM_NewView)->Apply(view_args)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Recomposite)->Apply(view_args)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClipMove)->Apply(view_args)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClipMoveWholePlane)->Apply(view_args)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // Run through its launcher, the program waits passively (bsr/threading.hpp).
  benchmark::AddCustomContext("openmp_wait_policy", bsr::openmp_wait_policy());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
