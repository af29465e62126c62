#pragma once
// Stage 1's intensity of each label away from its boundaries (interior_means.cpp), which the
// ramp fit's plateaus and a hollow wall's sub-voxel offset take (surface_stage.cpp).
#include <vector>

#include "bsr/volume.hpp"

namespace bsr::detail {

// Each label's intensity away from its boundaries: the mean over its voxels whose six face
// neighbours share their label (NaN for a label with no such voxel; on grids over kFullPass
// voxels, those on every other row of every other slice). The ramp fit takes its
// plateaus from here where a third material lies in its neighbourhood (normal_of_voxel), and
// a hollow wall its substance's intensity (inside_intensity). Done once per volume
// (compute_normals keeps it), over kMeanSlabs slabs of slices whose bounds depend only on the
// grid, each summed in order and the slabs added in order, so that every bit of the means,
// and with them of the normals, is the same for any thread count. The third-material fit took
// BM_SurfaceDetermination/3 (the 512x512x40 head at 0.7/0.7/5, two threads) from 548-624 ms
// to 719-720 ms in alternating runs on 2026-12-23, when this pass ran on one thread: most of
// that head's voxels see a third material within the fit's reach, so they pay for
// outside_label and the third-material scan, besides this pass.
std::vector<double> interior_means(const Volume& volume, int threads);

}  // namespace bsr::detail
