#pragma once
#include <cstdint>
#include <vector>

#include "internal/view_transform.hpp"

namespace bsr::detail {

// Stage 3's footprint: under orthographic projection every voxel box projects to the same
// convex hexagon (the paper's "all voxels give identical footprints"). Only the voxel's
// sub-pixel position changes which pixel centres the hexagon covers, so the table holds one
// pixel set per sub-pixel phase cell, made conservative over the cell (the hexagon's
// Minkowski sum with the cell). Coverage of an exact voxel-box union is then hole-free and
// overshoots by at most half a cell diagonal.
//
// Each covered pixel is kept with the parts of its per-pixel arithmetic that do not depend on
// the voxel, so the splat kernel does no per-row set-up: for pixel offset (dx, dy) from the
// voxel's integer position and voxel fraction (fu, fv), the ray's offset from the voxel centre
// is (ox - fu, oy - fv) with o = d + 1/2, and the box's face planes (ViewTransform) give
//   entry = max_k (entry_k - (p_k fu + q_k fv)),  exit = min_k (exit_k - (p_k fu + q_k fv)).
class FootprintTable {
 public:
  struct Pixel {
    std::int16_t dx, dy;
    float ox, oy;
    float entry[3];  // c_k + p_k ox + q_k oy
    float exit[3];   // -c_k + p_k ox + q_k oy
    // All ones on the padding that makes every phase's list equally long (a copy of one of
    // its pixels, whose key this turns into the empty key): the splat's hidden test and its
    // plane and box loops then run the same number of times for every voxel, a branch the CPU
    // predicts. The rim test's longer body takes the phase's own pixels (splat_stage.cpp).
    std::uint64_t pad;
  };
  struct Extent {
    int dx0, dx1, dy0, dy1;  // inclusive; empty when dx1 < dx0
  };

  // phases per pixel axis is asked for; fewer are taken where the voxel is so many pixels wide
  // that the lists would hold more than kMaxEntries pixels (phases() says which). Throws
  // bsr::Error where one voxel alone covers more than kMaxEntries pixels.
  static FootprintTable build(const ViewTransform& vt, int phases);
  static constexpr int kMaxEntries = 1 << 20;  // 48 MB of Pixel

  int phases() const { return phases_; }
  double half_width() const { return half_w_; }
  double half_height() const { return half_h_; }
  const Pixel* begin(int phase) const { return pixels_.data() + start_[phase]; }
  const Pixel* end(int phase) const { return pixels_.data() + start_[phase + 1]; }
  // Whether some phase covers no pixel (a footprint smaller than a pixel).
  bool has_empty_phase() const { return has_empty_phase_; }
  // Lists of at most this many pixels are also kept padded to one length.
  static constexpr int kMaxPadded = 16;

  // The phase's pixels padded to padded_count(); 0: not padded (use begin() and end()).
  int padded_count() const { return padded_count_; }
  const Pixel* padded(int phase) const {
    return padded_.data() + static_cast<std::size_t>(phase) * padded_count_;
  }
  const Extent& extent(int phase) const { return extents_[static_cast<std::size_t>(phase)]; }
  // The rows every non-empty phase's pixels lie within, dy_min() <= dy <= dy_max() (empty when
  // every phase is: dy_min() > dy_max()).
  int dy_min() const { return dy_min_; }
  int dy_max() const { return dy_max_; }

 private:
  int phases_ = 1;
  double half_w_ = 0.0;
  double half_h_ = 0.0;
  std::vector<Pixel> pixels_;
  int padded_count_ = 0;
  bool has_empty_phase_ = false;
  int dy_min_ = 1 << 30, dy_max_ = -(1 << 30);
  std::vector<Pixel> padded_;
  std::vector<std::uint32_t> start_;
  std::vector<Extent> extents_;
};

}  // namespace bsr::detail
