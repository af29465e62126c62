#pragma once
#include <array>
#include <cstdint>

namespace bsr {

// The pipeline stages of the paper's figure 3 and docs/ARCHITECTURE.md's "Dirty stages" table.
// BehindCut (4b) is ours: the nearest surface behind the clip plane, where the cut removed a
// substance's nearest surface (bsr_core/src/cut_stage.cpp).
enum class Stage : std::uint8_t {
  Surfaces,
  Projection,
  Splatting,
  Shading,
  BehindCut,
  Compositing
};
inline constexpr std::size_t kStageCount = 6;
const char* to_string(Stage stage);

struct StageStats {
  std::uint64_t runs = 0;  // per substance for stages 1-4b, per frame for compositing
  double last_ms = 0.0;    // wall time of the stage in the last render()
  double total_ms = 0.0;
};

// What ran and what it cost. Tests assert on runs; the viewer shows the milliseconds.
struct Stats {
  std::array<StageStats, kStageCount> stages{};
  std::uint64_t voxels_projected = 0;    // last projection pass, all substances
  std::uint64_t voxels_back_facing = 0;  // skipped: no open face toward the viewer
  std::uint64_t voxels_off_screen = 0;   // skipped: footprint outside the screen
  // Projected but skipped in splatting: every footprint pixel already held a nearer depth of
  // the same substance (part of voxels_projected; where a substance's splat runs in several
  // bands of rows, within the band holding the voxel's centre row).
  std::uint64_t voxels_occluded = 0;
  // Projected voxels stage 4b (the layers behind the cut) splatted again, before its occlusion
  // test, all substances, summed over every render() since the last reset.
  std::uint64_t voxels_behind_cut = 0;
  std::uint64_t frames = 0;  // render() calls that produced a new frame

  StageStats& operator[](Stage s) { return stages[static_cast<std::size_t>(s)]; }
  const StageStats& operator[](Stage s) const { return stages[static_cast<std::size_t>(s)]; }
};

}  // namespace bsr
