#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace bsr::detail {

inline constexpr std::uint64_t kEmptyKey = std::numeric_limits<std::uint64_t>::max();

// Resize and assign for buffers whose size drifts from frame to frame (a turning view's
// substance rectangles, a moving clip polygon's): where v must grow it takes a quarter more
// than asked, so that it stops reallocating after a few frames (std::vector grows an assign
// or resize to exactly n), and writes the whole new capacity at once, so that its pages are
// faulted in then and not one frame at a time as later frames reach into the headroom.
template <typename T>
void reserve_for(std::vector<T>& v, std::size_t n) {
  if (n <= v.capacity()) return;
  const std::size_t kept = v.size();
  v.reserve(n + n / 4);
  v.resize(v.capacity());
  v.resize(kept);
}
template <typename T>
void resize_buffer(std::vector<T>& v, std::size_t n) {
  reserve_for(v, n);
  v.resize(n);
}
template <typename T>
void assign_buffer(std::vector<T>& v, std::size_t n, const T& value) {
  reserve_for(v, n);
  v.assign(n, value);
}
inline constexpr int kTileSize = 32;

// Floats mapped to unsigned integers that sort in the same order (negative values flip all
// bits, positive values flip the sign bit), so depth and voxel rank pack into one 64-bit
// z-buffer key: key = depth_bits << 32 | surface-list index. The minimum key is the nearest
// voxel, ties going to the lower voxel index, whatever order threads write in.
inline std::uint32_t ordered_bits(float f) {
  std::uint32_t u;
  static_assert(sizeof(u) == sizeof(f));
  __builtin_memcpy(&u, &f, sizeof(u));
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

inline float from_ordered_bits(std::uint32_t u) {
  const std::uint32_t bits = (u & 0x80000000u) ? (u & 0x7FFFFFFFu) : ~u;
  float f;
  __builtin_memcpy(&f, &bits, sizeof(f));
  return f;
}

// A pixel that the Surface footprint's trim left empty when it dropped it, with the key the
// dropped voxel would have stored there (stage 3; splat_stage.cpp refills it when it lies in
// the silhouette's interior).
struct TrimmedPixel {
  std::uint32_t pixel;  // buffer offset, y * w + x
  std::uint64_t key;
};

// What stage 3 keeps between frames to find the trimmed pixels that open a hole: the drops
// per band of rows (each band appends to its own), and one mark per buffer pixel, zero
// between frames.
struct TrimScratch {
  std::vector<std::vector<TrimmedPixel>> bands;
  std::vector<std::uint32_t> empty;  // the pixels a drop hit that the splat left empty
  std::vector<std::uint8_t> mark;    // 1: such a pixel; 2: visited by the flood
  std::vector<std::uint32_t> stack, component;
  // The trim's reach (splat_stage.cpp's refill rebuilds these when it changes): its square
  // in px^2, the offsets (dx, dy) within it and within 3 px, nearest first, and the disc's
  // half-width per row dy = -n..n.
  long reach_sq = -1;
  std::vector<std::array<std::int32_t, 2>> near;
  std::vector<std::int32_t> half_width;
  // The open chains' pixels that no uncovered pixel lies within 3 px of, and per row of their
  // rectangle grown by the reach, prefix counts of uncovered pixels (16 bits: a row is at most
  // the screen's 16384 pixels and twice the reach wide).
  std::vector<std::uint32_t> deep;
  std::vector<std::uint16_t> prefix;
};

// Stage 2-4 buffers of one substance, over the screen rectangle its voxels reach.
struct SubstanceBuffer {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<std::uint64_t> key;    // z-buffer: depth and voxel pointer (the paper's two)
  std::vector<float> shade;          // reflected intensity f(s), eq. 8
  std::vector<std::uint32_t> tiles;  // screen tiles holding at least one covered pixel
  TrimScratch trim;
};

// Stage 2 output: one record per voxel that survived face and screen culling.
struct ProjectedVoxel {
  float u, v;           // pixels
  float w;              // mm, of the voxel centre
  std::uint32_t index;  // into the substance's surface list
};

// The bounds of a run of kRunLength consecutive projection records (the last run of a chunk
// may be shorter): a run is a few rows of a slice, so it covers a small part of the screen and
// of the depth, and stage 4b skips most runs whole (cut_stage.cpp).
inline constexpr std::uint32_t kRunLength = 64;
struct ProjectedRun {
  float u0 = std::numeric_limits<float>::max(), u1 = -std::numeric_limits<float>::max();
  float v0 = std::numeric_limits<float>::max(), v1 = -std::numeric_limits<float>::max();
  float w0 = std::numeric_limits<float>::max(), w1 = -std::numeric_limits<float>::max();
};

}  // namespace bsr::detail
