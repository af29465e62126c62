// Stages 2-3: the footprint leaves no holes for any rotation, zoom and anisotropy.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <ostream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "bsr/error.hpp"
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
  long inside = 0;
  int rim_dropped = 0;  // Surface footprint: uncovered on the silhouette's edge (by design)
  Coverage& operator+=(const Coverage& o) {
    holes += o.holes;
    overshoot += o.overshoot;
    inside += o.inside;
    rim_dropped += o.rim_dropped;
    return *this;
  }
};

// Box footprint: the silhouette is that of the voxel boxes, exactly; no pixel in it may be
// missed. Surface footprint: it deliberately trims the boxes' staircase to the surface it
// estimates from partial volume, which is good to a fraction of a voxel, so it is held to the
// pixels inside both the boxes' and the analytic object's silhouettes by more than half the
// largest voxel spacing (and at least one pixel).
// Both silhouettes are taken over the view grown by that reach on every side (the same
// centre and pixel size, so its pixel (x + R, y + R) is the view's (x, y)): how far inside
// the silhouette an edge pixel lies depends on what lies beyond the image. (Clamping the
// neighbourhood at the image's edge instead counted every trimmed rim pixel in the first or
// last row or column as a hole wherever the silhouette crossed the edge: all three holes
// over NoHolesTenThousand's 20,000 views at z/x 1 and 2.5, on 2026-12-24, were such.)
// The analytic silhouette of a view: 1 where the pixel's ray meets the object.
using TruthMask = std::function<std::vector<std::uint8_t>(const View&)>;

Coverage check_view(const Volume& vol, Renderer& r, const View& view, Footprint footprint,
                    const TruthMask& truth_mask) {
  r.set_view(view);
  const Frame& f = r.render();
  const double largest = std::max({vol.spacing.x, vol.spacing.y, vol.spacing.z});
  const int reach = footprint == Footprint::Surface
                        ? std::max(1, static_cast<int>(std::ceil(0.5 * largest / view.pixel_mm)))
                        : 1;
  View grown = view;
  grown.width = view.width + 2 * reach;
  grown.height = view.height + 2 * reach;
  const int gw = grown.width, gh = grown.height;
  const auto at = [gw, reach](int x, int y) {  // the grown grid's index of view pixel (x, y)
    return static_cast<std::size_t>(y + reach) * gw + static_cast<std::size_t>(x + reach);
  };
  const glm::dvec3 centre = vol.center_world();
  const glm::dmat3 rt = glm::transpose(grown.rotation);
  const double back = -10.0 * vol.bounding_radius_mm();
  std::vector<std::uint8_t> sil(static_cast<std::size_t>(gw) * gh);
  Coverage c;
  for (int y = 0; y < gh; ++y) {
    for (int x = 0; x < gw; ++x) {
      const glm::dvec3 o = centre + rt * glm::dvec3((x + 0.5 - 0.5 * gw) * grown.pixel_mm,
                                                    (y + 0.5 - 0.5 * gh) * grown.pixel_mm, back);
      sil[static_cast<std::size_t>(y) * gw + x] = ray_hits_labels(vol, o, grown.forward()) ? 1 : 0;
    }
  }
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x) c.inside += sil[at(x, y)];
  }
  std::vector<std::uint8_t> must(f.pixel_count());
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x) {
      must[static_cast<std::size_t>(y) * view.width + x] = sil[at(x, y)];
    }
  }
  if (footprint == Footprint::Surface) {
    const std::vector<std::uint8_t> truth = truth_mask(grown);
    for (int y = 0; y < view.height; ++y) {
      for (int x = 0; x < view.width; ++x) {
        bool all = true;
        for (int dy = -reach; dy <= reach; ++dy) {
          for (int dx = -reach; dx <= reach; ++dx) {
            const std::size_t q = at(x + dx, y + dy);
            all = all && sil[q] && truth[q];
          }
        }
        must[static_cast<std::size_t>(y) * view.width + x] = all ? 1 : 0;
      }
    }
  }
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * view.width + x;
      if (f.substance[p] >= 0) {
        bool near = false;
        for (int dy = -1; dy <= 1 && !near; ++dy) {
          for (int dx = -1; dx <= 1 && !near; ++dx) near = sil[at(x + dx, y + dy)] != 0;
        }
        if (!near) ++c.overshoot;
      } else if (must[p]) {
        ++c.holes;
      } else if (sil[at(x, y)]) {
        ++c.rim_dropped;
      }
    }
  }
  return c;
}

// The phantom's own analytic silhouette, from its ray tracer.
TruthMask phantom_mask(const Scene& scene) {
  return [&scene](const View& view) {
    const phantom::Truth t =
        scene.phantom.trace(*scene.volume, scene.substances, view, Light{}, std::nullopt);
    std::vector<std::uint8_t> m(t.substance.size());
    for (std::size_t p = 0; p < m.size(); ++p) m[p] = t.substance[p] >= 0 ? 1 : 0;
    return m;
  };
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
    const Coverage c = check_view(*scene.volume, r, view, footprint, phantom_mask(scene));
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

// Ten thousand seeded views per slice spacing (z/x 1, 2.5, 5 and 8), with the default
// Surface footprint, on a sphere (radius 20 mm), an ellipsoid (20/15/12 mm) and a thin shell
// (20/17 mm), box-sampled, each label-only and with its partial-volume intensity (1,400 views
// each), and on the phantom (1,600): no pixel inside both the voxel boxes' and the analytic
// silhouettes by more than half the largest spacing may be left uncovered, and none may be
// covered more than a pixel outside the boxes' silhouette (check_view). The accuracy issue's
// bound is zero holes. Measured 2026-12-24, out of 21.6-22.2 M silhouette pixels a spacing:
// 0, 0, 0 and 0 holes at z/x 1, 2.5, 5 and 8. Before the refill kept a trimmed chain empty
// only within the trim's reach of an uncovered pixel (trim_refill.cpp), z/x 8 had 97, all on
// the thin shell, whose 3 mm wall on 8 mm slices leaves the label volume a sieve of patches:
// chains of trimmed pixels ran from real gaps between them far into the silhouette. Before
// stage 3 refilled the trimmed pixels that covered
// ones enclose (trim_refill.cpp), with the looser trim of that day (no box_offset, no drop
// behind a closed face), 0, 0, 153 and 3,491 (and 1, 2, 168 and 3,595 with the
// neighbourhood clamped at the image's edge, check_view); with the refill and that trim,
// 0, 0, 0 and 45; with the tighter trim and a 0.25 px margin (0.1 px now), 0, 0, 0 and 83.
// The 1,000-view NoHoles tests above, on the phantom alone, saw none.
// The ellipsoid's silhouette: the pixel's ray, through the world origin's projection, meets
// x^T diag(1/r^2) x = 1 where its quadratic has real roots.
TruthMask ellipsoid_mask(const Ellipsoid& e, const glm::dvec3& centre) {
  return [e, centre](const View& view) {
    const glm::dmat3 rt = glm::transpose(view.rotation);
    const glm::dvec3 d = view.forward() / e.radii;
    std::vector<std::uint8_t> m(static_cast<std::size_t>(view.width) * view.height);
    for (int y = 0; y < view.height; ++y) {
      for (int x = 0; x < view.width; ++x) {
        const glm::dvec3 o =
            (centre + rt * glm::dvec3((x + 0.5 - 0.5 * view.width) * view.pixel_mm,
                                      (y + 0.5 - 0.5 * view.height) * view.pixel_mm, 0.0)) /
            e.radii;
        const double a = glm::dot(d, d), b = glm::dot(o, d), c = glm::dot(o, o) - 1.0;
        m[static_cast<std::size_t>(y) * view.width + x] = b * b - a * c >= 0.0 ? 1 : 0;
      }
    }
    return m;
  };
}

class NoHolesTenThousand : public ::testing::TestWithParam<double> {};

TEST_P(NoHolesTenThousand, SeededViewsOnShapesAndThePhantom) {
  const double ratio = GetParam();
  const glm::dvec3 spacing(1.0, 1.0, ratio);
  std::mt19937_64 rng(static_cast<std::uint64_t>(20261223 + ratio * 10));
  std::uniform_real_distribution<double> log_zoom(std::log(0.5), std::log(4.0));
  int holes = 0, overshoot = 0, views = 0;
  long inside = 0;
  const auto run = [&](const Volume& vol, Renderer& r, const TruthMask& mask, int count,
                       const std::string& what) {
    int bad = 0;
    for (int i = 0; i < count; ++i) {
      View view = View::anterior(64, 64, 1.0 / std::exp(log_zoom(rng)));
      view.rotation = random_rotation(rng);
      const Coverage c = check_view(vol, r, view, Footprint::Surface, mask);
      bad += c.holes + c.overshoot;
      holes += c.holes;
      overshoot += c.overshoot;
      inside += c.inside;
      ++views;
    }
    EXPECT_EQ(bad, 0) << what << " at z/x " << ratio;
  };
  const Ellipsoid shapes[] = {
      {glm::dvec3(20.0)}, {glm::dvec3(20.0, 15.0, 12.0)}, {glm::dvec3(20.0), 17.0}};
  const char* names[] = {"sphere", "ellipsoid", "shell"};
  for (int s = 0; s < 3; ++s) {
    for (const bool with_intensity : {false, true}) {
      const auto vol = box_sampled(shapes[s], spacing, with_intensity, 6.0);
      Substance sub;
      sub.name = names[s];
      sub.label = 1;
      Renderer r(vol, {sub});
      run(*vol, r, ellipsoid_mask(shapes[s], vol->center_world()), 1400,
          std::string(names[s]) + (with_intensity ? " with intensity" : " label-only"));
    }
  }
  const Scene scene =
      make_scene(24, 24, std::max<std::int64_t>(4, std::llround(24.0 / ratio)), spacing);
  Renderer r(scene.volume, scene.substances);
  run(*scene.volume, r, phantom_mask(scene), 1600, "phantom");
  std::printf("z/x %.1f: %d views, %ld silhouette px, %d holes, %d px beyond 1 px\n", ratio, views,
              inside, holes, overshoot);
  EXPECT_EQ(views, 10000);
}

// The refill in the `core` run (the sweep above is outside it): the thin shell (20/17 mm)
// with intensity on 5 and 8 mm slices, where the trim's planes misplace the sieve of patches
// that a 3 mm wall leaves. 400 seeded views each, zero holes. With the refill taken out of
// splat_finish (splat_stage.cpp), 148 holes at z/x 5 (2026-12-24), and 363 at z/x 5 and 1,420
// at z/x 8 since the boxes are sampled 0.25 mm apart (box_sampled, 2026-12-25); with the refill
// opening a whole chain that reaches an uncovered pixel, not only within the trim's reach of one,
// 56 at z/x 8 (2026-12-24).
class NoHolesThinShell : public ::testing::TestWithParam<double> {};

TEST_P(NoHolesThinShell, KeepsItsInteriorOnThickSlices) {
  const double ratio = GetParam();
  const Ellipsoid shell{glm::dvec3(20.0), 17.0};
  const auto vol = box_sampled(shell, glm::dvec3(1.0, 1.0, ratio), true, 6.0);
  Substance sub;
  sub.name = "shell";
  sub.label = 1;
  Renderer r(vol, {sub});
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> log_zoom(std::log(0.5), std::log(4.0));
  int holes = 0;
  long inside = 0;
  for (int i = 0; i < 400; ++i) {
    View view = View::anterior(64, 64, 1.0 / std::exp(log_zoom(rng)));
    view.rotation = random_rotation(rng);
    const Coverage c =
        check_view(*vol, r, view, Footprint::Surface, ellipsoid_mask(shell, vol->center_world()));
    holes += c.holes + c.overshoot;
    inside += c.inside;
  }
  std::printf("thin shell at 1/1/%g: 400 views, %ld silhouette px, %d holes\n", ratio, inside,
              holes);
  EXPECT_EQ(holes, 0);
  EXPECT_GT(inside, 400000);
}

INSTANTIATE_TEST_SUITE_P(SliceSpacings, NoHolesThinShell, ::testing::Values(5.0, 8.0),
                         [](const auto& spacing_info) {
                           return "z_over_x_" +
                                  std::to_string(static_cast<int>(spacing_info.param));
                         });

INSTANTIATE_TEST_SUITE_P(SliceSpacings, NoHolesTenThousand, ::testing::Values(1.0, 2.5, 5.0, 8.0),
                         [](const auto& spacing_info) {
                           const double r = spacing_info.param;
                           return "z_over_x_" + std::to_string(static_cast<int>(r)) +
                                  (r != std::floor(r) ? "_5" : "");
                         });

// A volume of a few voxels fitted to the screen makes each voxel hundreds of pixels wide. The
// footprint table then takes fewer sub-pixel phases, so that its lists hold at most
// FootprintTable::kMaxEntries pixels (bsr_core/src/footprint_table.cpp): one voxel at 512x512
// had taken 0.49 GB and 1.5 s, and bad_alloc after 75 s at 4x zoom (2026-12-25). The coverage
// must stay exact: a 2x2x2 checker at 20 seeded rotations, each voxel 120-250 pixels wide.
std::shared_ptr<const Volume> checker_2x2x2() {
  auto v = std::make_shared<Volume>();
  v->dims[0] = v->dims[1] = v->dims[2] = 2;
  v->spacing = glm::dvec3(1.0);
  v->labels = {1, 0, 0, 1, 0, 1, 1, 0};
  return v;
}

TEST(BigVoxels, HundredsOfPixelsWideLeaveNoHoles) {
  const auto vol = checker_2x2x2();
  Substance sub;
  sub.label = 1;
  RendererOptions opt;
  opt.footprint = Footprint::Box;
  Renderer r(vol, {sub}, opt);
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> width_px(120.0, 250.0);
  Coverage all;
  for (int i = 0; i < 20; ++i) {
    View view = View::anterior(384, 384, 1.0 / width_px(rng));
    view.rotation = random_rotation(rng);
    all += check_view(*vol, r, view, Footprint::Box, TruthMask{});
  }
  std::printf(
      "2x2x2 checker, voxels 120-250 px: 20 views, %ld silhouette px, %d holes, %d px "
      "beyond 1 px\n",
      all.inside, all.holes, all.overshoot);
  EXPECT_EQ(all.holes, 0);
  EXPECT_EQ(all.overshoot, 0);
  EXPECT_GT(all.inside, 20 * 20000);
}

// The table's memory, one voxel 295 pixels wide (the one-voxel volume fitted to 512x512): at
// most kMaxEntries pixels of 48 bytes (48 MiB): +48.6 MiB, against +768.7 MiB with every phase
// (2026-12-25). Skipped under
// AddressSanitizer, whose quarantine keeps the table's freed growth resident.
// A volume of one voxel, label 1, as its only substance renders it.
Renderer one_voxel() {
  auto vol = std::make_shared<Volume>();
  vol->dims[0] = vol->dims[1] = vol->dims[2] = 1;
  vol->labels = {1};
  Substance sub;
  sub.label = 1;
  return Renderer(vol, {sub});
}

TEST(BigVoxels, AVoxelFittedToTheScreenTakesABoundedTable) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "peak memory is the sanitizer's, not the table's";
#endif
  Renderer r = one_voxel();
  const double radius = r.volume().bounding_radius_mm();
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const double before = static_cast<double>(u.ru_maxrss) / 1024.0;
  r.set_view(View::anterior(512, 512, 2.0 * radius / 512.0).orbited(30, 20));
  const Frame& f = r.render();
  getrusage(RUSAGE_SELF, &u);
  const double growth = static_cast<double>(u.ru_maxrss) / 1024.0 - before;
  int covered = 0;
  for (std::size_t p = 0; p < f.pixel_count(); ++p) covered += f.substance[p] >= 0 ? 1 : 0;
  std::printf("one voxel at 512x512: %d px covered, peak memory +%.1f MiB\n", covered, growth);
  EXPECT_GT(covered, 50000);
  EXPECT_LT(growth, 96.0);  // the table's 48 MiB bound, twice for its vector's growth
}

// Where one voxel alone would cover more than kMaxEntries pixels (the same voxel at 4x zoom),
// the view is refused by name, before any memory is taken.
TEST(BigVoxels, AVoxelOverAMillionPixelsIsRefusedWithWhatToDo) {
  Renderer r = one_voxel();
  r.set_view(View::anterior(512, 512, 0.25 * 2.0 * r.volume().bounding_radius_mm() / 512.0));
  try {
    r.render();
    ADD_FAILURE() << "rendered a voxel of more than a million pixels";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("zoom out"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bsr::test
