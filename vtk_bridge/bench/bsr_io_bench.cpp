// Google Benchmark of loading the real data in ../shared/data (skipped where absent).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "bsr_vtk/volume_loader.hpp"

namespace {

void BM_Load(benchmark::State& state, const char* relative) {
  const std::filesystem::path path = std::filesystem::path(BSR_SHARED_DATA_DIR) / relative;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared/data is absent");
    return;
  }
  for (auto _ : state) {
    const auto v = bsr::vtk::load_volume(path.string());
    benchmark::DoNotOptimize(v.volume.labels.data());
  }
  state.SetLabel(relative);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Load, frog_seg_nrrd, "frog/frog.seg.nrrd")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Load, frog_vti, "frog/frog_labels.vti")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Load, head_mr_f32_gzip, "nrrd/head_mr_f32_gzip.nrrd")
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
