// Google Benchmark of the VTK views' cut on the frog (../shared/data; skipped where absent):
// one frame of each ray cast at 512x512 with no cut, a whole-plane cut and a polygon cut, so
// the polygon's price (the CPU mapper's rows cast in three spans, vtkBSRPrismRayCastMapper;
// the GPU mapper's per-ray test in its shader) reads against the frames either side of it. A
// frame includes its cut's cap, one textured quad (docs/ARCHITECTURE.md: drawn as one quad per
// texel it cost about 80 ms of the whole-plane frame on llvmpipe). Runs under a display
// (xvfb-run here).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "bsr/clip_polygon.hpp"
#include "bsr_io/scene_loader.hpp"
#include "bsr_vtk/vtk_view.hpp"
#include "frog_scene.hpp"

namespace {

using bsr::bench::frog;

enum Cut { kNone = 0, kWholePlane = 1, kPolygon = 2 };

// range(0): the method (0 CPU ray cast, 1 GPU ray cast); range(1): the cut. A coronal square
// through the frog's centre, half the bounding radius on a side: a window onto the inside.
void BM_VtkCutFrame(benchmark::State& state) {
  const bsr::io::LoadedScene* scene = frog();
  if (scene == nullptr) {
    state.SkipWithError("../shared/data is absent");
    return;
  }
  const int size = 512;
  const bsr::Volume& v = *scene->volume;
  bsr::vtk::VtkViewOptions o;
  o.method =
      state.range(0) == 0 ? bsr::vtk::VtkMethod::RaycastCpu : bsr::vtk::VtkMethod::RaycastGpu;
  bsr::vtk::VtkView view(scene->volume, scene->substances, o);
  view.set_view(
      bsr::View::anterior(size, size, 2.0 * v.bounding_radius_mm() / size).orbited(30, 10));
  const glm::dvec3 c = v.center_world();
  const double h = 0.25 * v.bounding_radius_mm();
  bsr::ClipPolygon clip = bsr::ClipPolygon::from_plane_widget(
      c + glm::dvec3(-h, 0, -h), c + glm::dvec3(h, 0, -h), c + glm::dvec3(-h, 0, h));
  const auto cut = static_cast<Cut>(state.range(1));
  clip.extent = cut == kPolygon ? bsr::ClipExtent::Polygon : bsr::ClipExtent::WholePlane;
  if (cut != kNone) view.set_clip(clip);
  benchmark::DoNotOptimize(view.render_offscreen().rgba.data());  // the first frame's set-up
  for (auto _ : state) {
    const bsr::Frame f = view.render_offscreen();
    benchmark::DoNotOptimize(f.rgba.data());
  }
  static const char* const kCuts[] = {"no cut", "whole plane", "polygon"};
  state.SetLabel(std::string(bsr::vtk::to_string(o.method)) + ", " + kCuts[cut]);
}
BENCHMARK(BM_VtkCutFrame)
    ->ArgsProduct({{0, 1}, {kNone, kWholePlane, kPolygon}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
