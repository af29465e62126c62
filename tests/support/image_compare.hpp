#pragma once
// Image regression after f3d's tests: SSIM against a checked-in baseline with one named
// default threshold; a test that needs another says why; a failing test saves its image.
#include <string>

#include "bsr/frame.hpp"

namespace bsr::test {

// Structural similarity of the two frames (bsr::vtk::ssim, OpenCV); 1 means identical.
double ssim(const Frame& a, const Frame& b);

// The default bound on SSIM against a baseline. Measured on the phantom at 256x256 (printed by
// `ImageBaselines.OneDegreeTurnFailsTheDefault`): the same scene turned by one degree scores
// 0.974 (CPU ray cast) to 0.984 (BSR), a re-render 1.0000 for every method. 0.99 fails a
// change the size of a one-degree turn and leaves room for rounding between Mesa builds.
inline constexpr double kDefaultSsimThreshold = 0.99;

struct BaselineResult {
  bool passed = false;
  double ssim = 0.0;
  std::string message;  // what was compared, the figure, and where a failing image went
};

// Compares `frame` with tests/baselines/<name>.png. On failure (or with no baseline) writes
// <name>.actual.png into `out_dir` for review. With BSR_UPDATE_BASELINES=1 in the environment
// it writes the baseline instead (and passes), for a reviewed change of the renderers.
BaselineResult compare_with_baseline(const Frame& frame, const std::string& name,
                                     const std::string& out_dir,
                                     double threshold = kDefaultSsimThreshold);

}  // namespace bsr::test
