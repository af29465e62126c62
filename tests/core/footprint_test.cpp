// Stages 2-3: the footprint leaves no holes for any rotation, zoom and anisotropy.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <ostream>
#include <random>
#include <tuple>

#include "scene.hpp"

// Readable parameters in test listings (GoogleTest would print raw bytes).
namespace glm {
inline void PrintTo(const dvec3& v, std::ostream* os) { *os << v.x << "/" << v.y << "/" << v.z; }
}  // namespace glm

namespace bsr {
inline void PrintTo(Footprint f, std::ostream* os) { *os << to_string(f); }
}  // namespace bsr

namespace bsr::test {
namespace {

// Exact silhouette of the union of all labelled voxel boxes: does the pixel's ray (from
// the front, along the view direction) pass through any voxel with a label? Amanatides-Woo
// traversal in index space, where every box is the unit cube around an integer point.
bool ray_hits_labels(const Volume& v, const glm::dvec3& origin_world, const glm::dvec3& dir_world) {
  const glm::dvec3 o = v.world_to_index(origin_world);
  const glm::dvec3 d = (glm::inverse(v.direction) * dir_world) / v.spacing;
  // Clip the ray to the grid's box [-0.5, n - 0.5].
  double t0 = -std::numeric_limits<double>::infinity(),
         t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double lo = -0.5, hi = static_cast<double>(v.dims[a]) - 0.5;
    if (d[a] == 0.0) {
      if (o[a] < lo || o[a] > hi) return false;
      continue;
    }
    double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 < t1)) return false;
  const double tstart = t0 + 1e-12 * std::max(1.0, std::abs(t0));
  glm::dvec3 p = o + tstart * d;
  std::int64_t cell[3];
  double next[3], step_t[3];
  int step[3];
  for (int a = 0; a < 3; ++a) {
    cell[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(p[a] + 0.5)), 0,
                                       v.dims[a] - 1);
    if (d[a] > 0) {
      step[a] = 1;
      next[a] = tstart + (static_cast<double>(cell[a]) + 0.5 - p[a]) / d[a];
      step_t[a] = 1.0 / d[a];
    } else if (d[a] < 0) {
      step[a] = -1;
      next[a] = tstart + (static_cast<double>(cell[a]) - 0.5 - p[a]) / d[a];
      step_t[a] = -1.0 / d[a];
    } else {
      step[a] = 0;
      next[a] = std::numeric_limits<double>::infinity();
      step_t[a] = 0;
    }
  }
  const std::int64_t nx = v.dims[0], ny = v.dims[1];
  while (true) {
    if (v.labels[static_cast<std::size_t>(cell[0] + nx * (cell[1] + ny * cell[2]))] != 0)
      return true;
    const int a = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
    if (next[a] > t1) return false;
    cell[a] += step[a];
    if (cell[a] < 0 || cell[a] >= v.dims[a]) return false;
    next[a] += step_t[a];
  }
}

struct Coverage {
  int holes = 0;      // inside the exact silhouette, not covered
  int overshoot = 0;  // covered, but no silhouette pixel within one pixel
  int inside = 0;
  int rim_dropped = 0;  // Surface footprint: uncovered on the silhouette's edge (by design)
};

// Box footprint: the silhouette is that of the voxel boxes, exactly; no pixel in it may be
// missed. Surface footprint: it deliberately trims the boxes' staircase to the surface it
// estimates from partial volume, which is good to a fraction of a voxel, so it is held to the
// pixels inside both the boxes' and the analytic object's silhouettes by more than half the
// largest voxel spacing (and at least one pixel).
Coverage check_view(const Scene& scene, Renderer& r, const View& view, Footprint footprint) {
  const Volume& vol = *scene.volume;
  r.set_view(view);
  const Frame& f = r.render();
  const glm::dvec3 centre = vol.center_world();
  const glm::dmat3 rt = glm::transpose(view.rotation);
  const double back = -10.0 * vol.bounding_radius_mm();
  std::vector<std::uint8_t> sil(f.pixel_count());
  Coverage c;
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x) {
      const glm::dvec3 o =
          centre + rt * glm::dvec3((x + 0.5 - 0.5 * view.width) * view.pixel_mm,
                                   (y + 0.5 - 0.5 * view.height) * view.pixel_mm, back);
      const std::size_t p = static_cast<std::size_t>(y) * view.width + x;
      sil[p] = ray_hits_labels(vol, o, view.forward()) ? 1 : 0;
      c.inside += sil[p];
    }
  }
  std::vector<std::uint8_t> must(sil);
  if (footprint == Footprint::Surface) {
    const phantom::Truth truth =
        scene.phantom.trace(vol, scene.substances, view, Light{}, std::nullopt);
    std::vector<std::uint8_t> both(sil.size());
    for (std::size_t p = 0; p < sil.size(); ++p) both[p] = sil[p] && truth.substance[p] >= 0;
    const double largest = std::max({vol.spacing.x, vol.spacing.y, vol.spacing.z});
    const int reach = std::max(1, static_cast<int>(std::ceil(0.5 * largest / view.pixel_mm)));
    for (int y = 0; y < view.height; ++y) {
      for (int x = 0; x < view.width; ++x) {
        bool all = true;
        for (int dy = -reach; dy <= reach; ++dy) {
          for (int dx = -reach; dx <= reach; ++dx) {
            const int xx = std::clamp(x + dx, 0, view.width - 1),
                      yy = std::clamp(y + dy, 0, view.height - 1);
            all = all && both[static_cast<std::size_t>(yy) * view.width + xx];
          }
        }
        must[static_cast<std::size_t>(y) * view.width + x] = all ? 1 : 0;
      }
    }
  }
  for (std::size_t p = 0; p < sil.size(); ++p) {
    if (f.substance[p] >= 0) continue;
    if (must[p]) {
      ++c.holes;
    } else if (sil[p]) {
      ++c.rim_dropped;
    }
  }
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x) {
      if (f.substance[static_cast<std::size_t>(y) * view.width + x] < 0) continue;
      bool near = false;
      for (int dy = -1; dy <= 1 && !near; ++dy) {
        for (int dx = -1; dx <= 1 && !near; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < view.width && yy < view.height) {
            near = sil[static_cast<std::size_t>(yy) * view.width + xx] != 0;
          }
        }
      }
      if (!near) ++c.overshoot;
    }
  }
  return c;
}

class NoHoles : public ::testing::TestWithParam<std::tuple<glm::dvec3, Footprint>> {};

TEST_P(NoHoles, ThousandRandomRotationsAndZooms) {
  const glm::dvec3 spacing = std::get<0>(GetParam());
  const Footprint footprint = std::get<1>(GetParam());
  const double extent = 24.0;
  const Scene scene = make_scene(static_cast<std::int64_t>(extent / spacing.x),
                                 static_cast<std::int64_t>(extent / spacing.y),
                                 static_cast<std::int64_t>(extent / spacing.z), spacing);
  RendererOptions opt;
  opt.footprint = footprint;
  Renderer r(scene.volume, scene.substances, opt);
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> log_zoom(std::log(0.5), std::log(4.0));
  const double voxel = std::min({spacing.x, spacing.y, spacing.z});
  int holes = 0, overshoot = 0, rim = 0, worst_view = -1;
  long inside = 0;
  for (int i = 0; i < 1000; ++i) {
    View view = View::anterior(64, 64, voxel / std::exp(log_zoom(rng)));
    view.rotation = random_rotation(rng);
    const Coverage c = check_view(scene, r, view, footprint);
    rim += c.rim_dropped;
    if (c.holes + c.overshoot > 0 && worst_view < 0) worst_view = i;
    holes += c.holes;
    overshoot += c.overshoot;
    inside += c.inside;
  }
  std::printf(
      "%s footprint, spacing %.1f/%.1f/%.1f: 1000 views, %ld silhouette px, %d holes, "
      "%d px beyond 1 px, %d rim px trimmed\n",
      to_string(footprint), spacing.x, spacing.y, spacing.z, inside, holes, overshoot, rim);
  EXPECT_EQ(holes, 0) << "first bad view " << worst_view;
  EXPECT_EQ(overshoot, 0) << "first bad view " << worst_view;
  EXPECT_GT(inside, 100000);
}

INSTANTIATE_TEST_SUITE_P(SpacingsAndFootprints, NoHoles,
                         ::testing::Combine(::testing::Values(glm::dvec3(1.0, 1.0, 1.0),
                                                              glm::dvec3(0.9, 0.9, 4.5)),
                                            ::testing::Values(Footprint::Box, Footprint::Surface)),
                         [](const auto& param_info) {
                           return std::string(std::get<0>(param_info.param).z > 1.0
                                                  ? "Anisotropic_0_9_0_9_4_5"
                                                  : "Isotropic_1_1_1") +
                                  "_" + to_string(std::get<1>(param_info.param));
                         });

}  // namespace
}  // namespace bsr::test
