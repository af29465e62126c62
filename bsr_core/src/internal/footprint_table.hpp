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
class FootprintTable {
 public:
  struct Span {
    std::int16_t dy;
    std::int16_t x0;
    std::int16_t x1;  // inclusive
  };

  static FootprintTable build(const ViewTransform& vt, int phases);

  int phases() const { return phases_; }
  double half_width() const { return half_w_; }
  double half_height() const { return half_h_; }
  const Span* begin(int phase) const { return spans_.data() + start_[phase]; }
  const Span* end(int phase) const { return spans_.data() + start_[phase + 1]; }
  std::size_t total_spans() const { return spans_.size(); }

 private:
  int phases_ = 1;
  double half_w_ = 0.0;
  double half_h_ = 0.0;
  std::vector<Span> spans_;
  std::vector<std::uint32_t> start_;
};

}  // namespace bsr::detail
