// Stage 3's refill of the pixels the Surface footprint's trim emptied inside a silhouette
// (splat_finish, splat_stage.cpp).
#include "internal/trim_refill.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

namespace bsr::detail {

namespace {

// How far inside the voxels' footprints the trim may legitimately empty a pixel. A covered
// pixel lies in the projected box of a voxel whose centre is inside the substance, so the
// footprints reach past the true silhouette by at most the box's projected half-diagonal
// r = max_s |P (a0 + s1 a1 + s2 a2)| / 2 (a_k the index steps on the screen, s the four
// diagonals' signs). A pixel the trim rightly empties lies outside the true silhouette, so
// where the background beside it is wider than the voxels can resolve, an uncovered pixel lies
// within about r of it. An emptied pixel farther than that from every uncovered pixel is taken
// for a hole the voxels' planes cut: a shell thinner than the slices, seen edge-on, is a sieve
// of patches in the labels, and its trimmed chains ran from a real gap between patches far
// into its silhouette. The cost: a gap narrower than about 2r between two parts of one
// substance may be bridged where it runs far from open background.
double trim_reach_px(const ViewTransform& vt) {
  double longest = 0.0;
  for (const double s1 : {1.0, -1.0}) {
    for (const double s2 : {1.0, -1.0}) {
      const glm::dvec3 d = vt.a[0] + s1 * vt.a[1] + s2 * vt.a[2];
      longest = std::max(longest, std::hypot(d.x, d.y));
    }
  }
  // One pixel more: coverage is sampled at pixel centres, so the uncovered pixel nearest a
  // footprint's edge may lie up to a pixel beyond it. Measured: with no such pixel the refill
  // bridges real gaps (substance mismatch 0.30 -> 1.39 % in Accuracy.IsotropicOneVoxelPerPixel,
  // accuracy_test.cpp); with it every Accuracy figure is as without the reach, or better.
  return 0.5 * longest + 1.0;
}

// Within this many pixels an uncovered pixel is looked for offset by offset; farther, by rows.
constexpr long kNearSq = 9;

void prepare_reach(const ViewTransform& vt, TrimScratch& t) {
  const double r = trim_reach_px(vt);
  const long r_sq = std::lround(std::floor(r * r));
  if (r_sq == t.reach_sq) return;
  t.reach_sq = r_sq;
  t.near.clear();
  const int n = static_cast<int>(std::floor(r));
  const long near_sq = std::min(r_sq, kNearSq);
  for (int dy = -3; dy <= 3; ++dy) {
    for (int dx = -3; dx <= 3; ++dx) {
      const long d_sq = static_cast<long>(dx) * dx + static_cast<long>(dy) * dy;
      if (d_sq > 0 && d_sq <= near_sq) t.near.push_back({dx, dy});
    }
  }
  const auto nearer = [](const std::array<std::int32_t, 2>& a,
                         const std::array<std::int32_t, 2>& b) {
    const long da = static_cast<long>(a[0]) * a[0] + static_cast<long>(a[1]) * a[1];
    const long db = static_cast<long>(b[0]) * b[0] + static_cast<long>(b[1]) * b[1];
    return da != db ? da < db : a < b;
  };
  std::sort(t.near.begin(), t.near.end(), nearer);
  // dx^2 + dy^2 <= r_sq: |dx| up to the largest k with k^2 <= r_sq - dy^2.
  t.half_width.assign(2 * static_cast<std::size_t>(n) + 1, 0);
  for (int dy = -n; dy <= n; ++dy) {
    const long rest = r_sq - static_cast<long>(dy) * dy;
    auto k = static_cast<long>(std::sqrt(static_cast<double>(rest)));
    while (k * k > rest) --k;
    while ((k + 1) * (k + 1) <= rest) ++k;
    const int slot = dy + n;
    t.half_width[static_cast<std::size_t>(slot)] = static_cast<std::int32_t>(k);
  }
}

// Whether pixel (x, y) of the buffer, or beyond it, is one no footprint covers: beyond the
// buffer on the screen it is (the buffer spans the footprints), beyond the screen it is taken
// as covered (as in the flood), and a pixel of any chain (mark non-zero) is covered.
bool uncovered_at(const ViewTransform& vt, const SubstanceBuffer& buffer, int x, int y) {
  if (x < 0 || y < 0 || x >= buffer.w || y >= buffer.h) {
    const int sx = buffer.x0 + x, sy = buffer.y0 + y;
    return sx >= 0 && sy >= 0 && sx < vt.width && sy < vt.height;
  }
  const std::size_t q = static_cast<std::size_t>(y) * buffer.w + x;
  return buffer.trim.mark[q] == 0 && buffer.key[q] == kEmptyKey;
}

// Whether an uncovered pixel lies within 3 px (and the reach) of buffer pixel p, nearest first.
bool uncovered_near(const ViewTransform& vt, const SubstanceBuffer& buffer, std::uint32_t p) {
  const int x = static_cast<int>(p % static_cast<std::uint32_t>(buffer.w));
  const int y = static_cast<int>(p / static_cast<std::uint32_t>(buffer.w));
  for (const auto& [dx, dy] : buffer.trim.near) {
    if (uncovered_at(vt, buffer, x + dx, y + dy)) return true;
  }
  return false;
}

// For the deep pixels (none within 3 px): each row of the disc of the reach about a pixel is
// one difference of prefix counts, over the deep pixels' rectangle grown by the reach and cut
// to the screen, so a pixel costs 2n + 1 reads, not the disc's pi n^2 (n up to 80 px when a
// 1/1/8 volume is zoomed to 20 px/mm). The pixels whose disc holds an uncovered pixel are
// emptied.
void empty_deep_within_reach(const ViewTransform& vt, SubstanceBuffer& buffer) {
  TrimScratch& t = buffer.trim;
  if (t.deep.empty()) return;
  const int n = static_cast<int>(t.half_width.size() / 2);
  const auto w = static_cast<std::uint32_t>(buffer.w);
  int x0 = buffer.w, y0 = buffer.h, x1 = -1, y1 = -1;
  for (const std::uint32_t p : t.deep) {
    const int x = static_cast<int>(p % w), y = static_cast<int>(p / w);
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  // In buffer coordinates, cut to the screen (beyond it nothing counts as uncovered).
  x0 = std::max(x0 - n, -buffer.x0);
  y0 = std::max(y0 - n, -buffer.y0);
  x1 = std::min(x1 + n, vt.width - 1 - buffer.x0);
  y1 = std::min(y1 + n, vt.height - 1 - buffer.y0);
  const int width_cols = x1 - x0 + 2;
  const auto cols = static_cast<std::size_t>(width_cols);
  assert(cols <= 65536);
  t.prefix.resize(cols * static_cast<std::size_t>(y1 - y0 + 1));
  for (int y = y0; y <= y1; ++y) {
    std::uint16_t* row = t.prefix.data() + static_cast<std::size_t>(y - y0) * cols;
    row[0] = 0;
    for (int x = x0; x <= x1; ++x) {
      row[x - x0 + 1] =
          static_cast<std::uint16_t>(row[x - x0] + (uncovered_at(vt, buffer, x, y) ? 1 : 0));
    }
  }
  std::uint64_t* const keys = buffer.key.data();
  for (const std::uint32_t p : t.deep) {
    const int x = static_cast<int>(p % w), y = static_cast<int>(p / w);
    for (int dy = -n; dy <= n; ++dy) {
      const int yy = y + dy;
      if (yy < y0 || yy > y1) continue;
      const int slot = dy + n;
      const int hw = t.half_width[static_cast<std::size_t>(slot)];
      const int xa = std::max(x - hw, x0), xb = std::min(x + hw, x1);
      if (xa > xb) continue;
      const std::uint16_t* row = t.prefix.data() + static_cast<std::size_t>(yy - y0) * cols;
      if (row[xb - x0 + 1] != row[xa - x0]) {
        keys[p] = kEmptyKey;
        break;
      }
    }
  }
}

}  // namespace

// The trim may only wear the silhouette away from outside: a pixel it emptied is left empty
// where a chain of such pixels (8-connected) reaches a pixel no voxel of the substance covers
// on the screen (past the screen's edge the substance is taken to go on), and refilled with
// the nearest key dropped on it where covered pixels enclose it. Each voxel's trim is decided
// by its own surface plane, so where neighbours' planes disagree, or where the substance is
// thinner than a slice (a 3 mm shell on 5 or 8 mm slices, a sieve of patches in the labels),
// a ray that passes one voxel's corner was trimmed although covered pixels surround it: a
// hole in the surface (NoHolesTenThousand, footprint_test.cpp). The flood runs over the
// emptied pixels alone (the bands keep only the drops on pixels empty at the time), and a refilled
// key is the minimum over the drops on its pixel, so the frame does not depend on the bands.
// An open chain's pixel is emptied only within trim_reach_px of an uncovered pixel: looked
// for offset by offset within 3 px (most rim pixels stop there), then by rows of the disc.
void refill_enclosed_trims(const ViewTransform& vt, SubstanceBuffer& buffer) {
  TrimScratch& t = buffer.trim;
  prepare_reach(vt, t);
  std::uint64_t* const keys = buffer.key.data();
  std::uint8_t* const mark = t.mark.data();
  // The pixels the splat left empty that a drop fell on, each marked 1 and holding its
  // nearest drop's key while the flood runs (mark 0 with a key: covered).
  t.empty.clear();
  t.deep.clear();
  for (const auto& band : t.bands) {
    for (const TrimmedPixel& d : band) {
      if (mark[d.pixel] != 0) {
        keys[d.pixel] = std::min(keys[d.pixel], d.key);
      } else if (keys[d.pixel] == kEmptyKey) {
        mark[d.pixel] = 1;
        keys[d.pixel] = d.key;
        t.empty.push_back(d.pixel);
      }
    }
  }
  const int w = buffer.w, h = buffer.h;
  for (const std::uint32_t seed : t.empty) {
    if (mark[seed] != 1) continue;
    t.stack.assign(1, seed);
    t.component.clear();
    mark[seed] = 2;
    bool open = false;  // reaches an uncovered pixel or the buffer's edge
    while (!t.stack.empty()) {
      const std::uint32_t p = t.stack.back();
      t.stack.pop_back();
      t.component.push_back(p);
      const int x = static_cast<int>(p % static_cast<std::uint32_t>(w));
      const int y = static_cast<int>(p / static_cast<std::uint32_t>(w));
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) {
            // Beyond the buffer but on the screen: uncovered (the buffer spans the
            // substance's footprints). Beyond the screen: unknown, taken as covered, since the
            // substance goes on there where the screen cuts its rectangle.
            const int sx = buffer.x0 + xx, sy = buffer.y0 + yy;
            open = open || (sx >= 0 && sy >= 0 && sx < vt.width && sy < vt.height);
            continue;
          }
          const auto q = static_cast<std::uint32_t>(yy * w + xx);
          if (mark[q] == 1) {
            mark[q] = 2;
            t.stack.push_back(q);
          } else if (mark[q] == 0 && keys[q] == kEmptyKey) {
            open = true;
          }
        }
      }
    }
    // An open chain is trimmed silhouette: empty again, but only within the trim's reach of
    // an uncovered pixel. An enclosed one keeps its keys.
    if (open) {
      for (const std::uint32_t p : t.component) {
        if (uncovered_near(vt, buffer, p)) {
          keys[p] = kEmptyKey;
        } else {
          t.deep.push_back(p);
        }
      }
    }
  }
  // Every chain's pixels still hold their marks, so emptying some does not change what counts
  // as uncovered: the order does not matter.
  empty_deep_within_reach(vt, buffer);
  for (const std::uint32_t p : t.empty) mark[p] = 0;
}

}  // namespace bsr::detail
