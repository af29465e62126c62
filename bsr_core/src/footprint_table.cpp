#include "internal/footprint_table.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>
#include <vector>

#include "bsr/error.hpp"

namespace bsr::detail {

namespace {

double cross2(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain; counter-clockwise, collinear points dropped.
std::vector<glm::dvec2> convex_hull(std::vector<glm::dvec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const glm::dvec2& a, const glm::dvec2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  std::vector<glm::dvec2> hull(2 * pts.size());
  std::size_t k = 0;
  for (const auto& p : pts) {
    while (k >= 2 && cross2(hull[k - 2], hull[k - 1], p) <= 1e-15) --k;
    hull[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    const auto& p = pts[i];
    while (k >= t && cross2(hull[k - 2], hull[k - 1], p) <= 1e-15) --k;
    hull[k++] = p;
  }
  hull.resize(k > 1 ? k - 1 : k);
  return hull;
}

}  // namespace

FootprintTable FootprintTable::build(const ViewTransform& vt, int phases) {
  if (phases < 1 || phases > 64) throw Error("footprint: phases must be 1..64");
  FootprintTable t;

  // The voxel box's eight corners on the screen, relative to its centre.
  std::vector<glm::dvec2> corners;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 l((c & 1) ? 0.5 : -0.5, (c & 2) ? 0.5 : -0.5, (c & 4) ? 0.5 : -0.5);
    const glm::dvec3 q = vt.a * l;
    corners.emplace_back(q.x, q.y);
  }
  const std::vector<glm::dvec2> hull = convex_hull(corners);
  for (const auto& c : corners) {
    t.half_w_ = std::max(t.half_w_, std::abs(c.x));
    t.half_h_ = std::max(t.half_h_, std::abs(c.y));
  }
  // Outward half-planes n.x <= h of the hull's edges (counter-clockwise in u-right, v-down
  // coordinates, so the outward normal of edge (a, b) is (dy, -dx)).
  struct HalfPlane {
    glm::dvec2 n;
    double h;
  };
  std::vector<HalfPlane> planes;
  for (std::size_t i = 0; i < hull.size() && hull.size() >= 3; ++i) {
    const glm::dvec2 a = hull[i];
    const glm::dvec2 b = hull[(i + 1) % hull.size()];
    glm::dvec2 n(b.y - a.y, -(b.x - a.x));
    const double len = glm::length(n);
    if (len < 1e-12) continue;
    n /= len;
    planes.push_back({n, glm::dot(n, a)});
  }
  // The table's size is the view's, not the file's alone: a volume of few voxels fitted to
  // the screen makes each voxel hundreds of pixels wide, and phases^2 lists of its pixels
  // took 0.49 GB and 1.5 s for a one-voxel volume at 512x512, and bad_alloc after 75 s
  // (12.7 GB) at 4x zoom or at 2048x2048 (2026-12-25). So one phase's list may hold at most
  // kMaxEntries pixels (bounded by the box the search below scans), and the phases shrink
  // until all the lists together hold at most as many. The coverage overshoots by half a
  // phase cell's diagonal, which matters against a voxel a pixel wide, not against one a
  // hundred wide; every voxel under about 125 pixels across keeps the phases asked for, so
  // the figures measured at about a pixel a voxel keep their bits.
  const double box_x = 2.0 * std::ceil(t.half_w_ + 1.0) + 1.0;
  const double box_y = 2.0 * std::ceil(t.half_h_ + 1.0) + 1.0;
  // A row of the box must also fit Pixel's int16 offsets.
  if (!(box_x * box_y <= kMaxEntries && box_x <= 32767.0 && box_y <= 32767.0)) {
    throw Error("a voxel of this view would cover about " +
                std::to_string(static_cast<long long>(std::min(box_x * box_y, 1e18))) +
                " pixels; BSR splats at most " + std::to_string(kMaxEntries) +
                " a voxel: zoom out or use a smaller view");
  }
  while (phases > 1 && static_cast<double>(phases) * phases * box_x * box_y > kMaxEntries) {
    --phases;
  }
  t.phases_ = phases;
  const double cell = 1.0 / phases;
  const double half_cell = 0.5 * cell;
  const double eps = 1e-9;
  const int reach_x = static_cast<int>(std::ceil(t.half_w_ + 1.0));
  const int reach_y = static_cast<int>(std::ceil(t.half_h_ + 1.0));

  t.start_.assign(static_cast<std::size_t>(phases) * static_cast<std::size_t>(phases) + 1, 0);
  for (int pv = 0; pv < phases; ++pv) {
    for (int pu = 0; pu < phases; ++pu) {
      const int phase = pv * phases + pu;
      t.start_[static_cast<std::size_t>(phase)] = static_cast<std::uint32_t>(t.pixels_.size());
      Extent ext{1 << 30, -(1 << 30), 1 << 30, -(1 << 30)};
      // Voxel centre at (iu + fu, iv + fv), fu in this cell; pixel (iu + dx) has its centre at
      // offset dx + 0.5 - fu from the voxel centre. Test the cell's centre against the hull
      // grown by the cell's support in each normal direction (exact Minkowski sum).
      const double fu = (pu + 0.5) * cell;
      const double fv = (pv + 0.5) * cell;
      for (int dy = -reach_y; dy <= reach_y; ++dy) {
        int first = 1 << 30;
        int last = -(1 << 30);
        const double py = dy + 0.5 - fv;
        if (std::abs(py) > t.half_h_ + half_cell + eps) continue;
        for (int dx = -reach_x; dx <= reach_x; ++dx) {
          const double px = dx + 0.5 - fu;
          if (std::abs(px) > t.half_w_ + half_cell + eps) continue;
          bool inside = !planes.empty();
          for (const auto& hp : planes) {
            const double grow = half_cell * (std::abs(hp.n.x) + std::abs(hp.n.y));
            if (hp.n.x * px + hp.n.y * py > hp.h + grow + eps) {
              inside = false;
              break;
            }
          }
          if (inside) {
            first = std::min(first, dx);
            last = std::max(last, dx);
          }
        }
        for (int dx = first; dx <= last; ++dx) {
          Pixel px{};
          px.dx = static_cast<std::int16_t>(dx);
          px.dy = static_cast<std::int16_t>(dy);
          px.ox = static_cast<float>(dx + 0.5);
          px.oy = static_cast<float>(dy + 0.5);
          for (int k = 0; k < 3; ++k) {
            if (k < vt.front_plane_count) {
              const glm::dvec3& pl = vt.front_planes[static_cast<std::size_t>(k)];
              px.entry[k] = static_cast<float>(pl.x + pl.y * (dx + 0.5) + pl.z * (dy + 0.5));
              px.exit[k] = static_cast<float>(-pl.x + pl.y * (dx + 0.5) + pl.z * (dy + 0.5));
            } else {
              px.entry[k] = -1e30f;  // an edge-on face never bounds the ray
              px.exit[k] = 1e30f;
            }
          }
          t.pixels_.push_back(px);
          ext.dx0 = std::min(ext.dx0, dx);
          ext.dx1 = std::max(ext.dx1, dx);
          ext.dy0 = std::min(ext.dy0, dy);
          ext.dy1 = std::max(ext.dy1, dy);
        }
      }
      t.extents_.push_back(ext);
    }
  }
  t.start_.back() = static_cast<std::uint32_t>(t.pixels_.size());
  const int nphases = phases * phases;
  for (int ph = 0; ph < nphases; ++ph) {
    t.padded_count_ = std::max(t.padded_count_, static_cast<int>(t.end(ph) - t.begin(ph)));
    t.has_empty_phase_ = t.has_empty_phase_ || t.end(ph) == t.begin(ph);
    const Extent& ext = t.extents_[static_cast<std::size_t>(ph)];
    if (ext.dx1 >= ext.dx0) {  // an empty phase splats nothing
      t.dy_min_ = std::min(t.dy_min_, ext.dy0);
      t.dy_max_ = std::max(t.dy_max_, ext.dy1);
    }
  }
  // Long lists (a voxel many pixels wide) gain nothing from padding, whose copy they would
  // double in memory: the loop's one mispredicted exit is then small against its length.
  if (t.padded_count_ > kMaxPadded) t.padded_count_ = 0;
  t.padded_.reserve(static_cast<std::size_t>(nphases) * t.padded_count_);
  for (int ph = 0; ph < nphases; ++ph) {
    const Pixel* first = t.begin(ph);
    const Pixel* last = t.end(ph);
    for (int k = 0; k < t.padded_count_; ++k) {
      Pixel px = first != last ? (first + k < last ? first[k] : last[-1]) : Pixel{};
      px.pad = first + k < last ? 0 : ~std::uint64_t{0};
      t.padded_.push_back(px);
    }
  }
  return t;
}

}  // namespace bsr::detail
