#pragma once
// The new-view benchmark's loop and counters, shared by bsr_core_bench (the phantoms) and
// bsr_io_bench (the frog), so that both report the same figure the same way.
#include <benchmark/benchmark.h>

#include "bsr/renderer.hpp"

namespace bsr::bench {

// Every substance's surface voxels (running stage 1 where it has not run).
inline std::size_t surface_voxels(const Renderer& r) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < r.substances().size(); ++i) n += r.surface_voxel_count(i);
  return n;
}

// Turns r's view by 1 degree a frame (each a new view: every stage after the first runs),
// orbiting to and fro over 40 degrees as a user's drag does. One sweep over the range comes
// first: the substances' buffers grow to the largest rectangles of the range (a quarter
// more), and the steady state after it allocates nothing. `timing_starts` runs just before
// the timed loop. Counters: surface_Mvox, ms_per_Mvox (stages 2-5 a frame per million
// surface voxels), each stage's ms a frame, and occluded_share (of the last view's projected
// voxels, the share the splat skipped as hidden).
template <typename TimingStarts>
void orbit_new_views(benchmark::State& state, Renderer& r, TimingStarts&& timing_starts) {
  const View view = r.view();
  int step = 0;
  const auto turn = [&] {
    const int k = step++ % 80;
    r.set_view(view.orbited(k < 40 ? k : 80 - k, 0.0));
    benchmark::DoNotOptimize(r.render().rgba.data());
  };
  for (int k = 0; k < 80; ++k) turn();
  r.reset_stats();
  timing_starts();
  for (auto _ : state) turn();
  const double mvox = static_cast<double>(surface_voxels(r)) / 1e6;
  const auto n = static_cast<double>(state.iterations());
  const Stats& st = r.stats();
  const double total = st[Stage::Projection].total_ms + st[Stage::Splatting].total_ms +
                       st[Stage::Shading].total_ms + st[Stage::Compositing].total_ms;
  state.counters["surface_Mvox"] = mvox;
  state.counters["ms_per_Mvox"] = total / n / mvox;
  state.counters["project_ms"] = st[Stage::Projection].total_ms / n;
  state.counters["splat_ms"] = st[Stage::Splatting].total_ms / n;
  state.counters["shade_ms"] = st[Stage::Shading].total_ms / n;
  state.counters["composite_ms"] = st[Stage::Compositing].total_ms / n;
  state.counters["occluded_share"] =
      st.voxels_projected > 0
          ? static_cast<double>(st.voxels_occluded) / static_cast<double>(st.voxels_projected)
          : 0.0;
}

}  // namespace bsr::bench
