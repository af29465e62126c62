// What a cut shows behind the plane (stage 4b, bsr_core/src/cut_stage.cpp): through a cut
// hollow substance its own far wall, at every spacing, with and without intensities.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "frame_bits.hpp"
#include "scene.hpp"

namespace bsr::test {
namespace {

// The shell of the accuracy measurements: outer radius 40 mm, inner 36, about the grid's centre.
constexpr double kOuter = 40.0;
constexpr double kInner = 36.0;
// The bound: at most 0.5 % of the pixels where the far wall is seen through the cut may be
// black. Measured 2026-12-24: none at any spacing here, 1/1/8 included; while stage 4b trimmed
// the layer behind the cut (splat_stage.cpp), 0.02-0.04 % at 1/1/2.5, 0.20-0.27 % at 1/1/5
// and 0.57 % label-only, 0.78 % with intensity at 1/1/8.
constexpr double kMaxBlackShare = 0.005;
// A pixel shows the far wall's inner side when its depth is within half the wall (2 mm) of it:
// the outer side lies a whole wall (4 mm) farther.
constexpr double kWallHalfMm = 0.5 * (kOuter - kInner);

std::shared_ptr<Volume> make_shell(const glm::dvec3& spacing, bool with_intensity) {
  auto v = std::make_shared<Volume>();
  for (int a = 0; a < 3; ++a) {
    v->dims[a] = static_cast<std::int64_t>(std::ceil(2.0 * (kOuter + 3.0) / spacing[a])) + 1;
  }
  v->spacing = spacing;
  const glm::dvec3 centre =
      0.5 *
      glm::dvec3(static_cast<double>(v->dims[0] - 1), static_cast<double>(v->dims[1] - 1),
                 static_cast<double>(v->dims[2] - 1)) *
      spacing;
  const auto n = static_cast<std::size_t>(v->voxel_count());
  v->labels.assign(n, 0);
  if (with_intensity) {
    v->intensity.assign(n, 0.0f);
    v->intensity_type = ScalarType::Float32;
  }
  const double ramp = std::min({spacing.x, spacing.y, spacing.z});
  std::size_t i = 0;
  for (std::int64_t z = 0; z < v->dims[2]; ++z) {
    for (std::int64_t y = 0; y < v->dims[1]; ++y) {
      for (std::int64_t x = 0; x < v->dims[0]; ++x, ++i) {
        const glm::dvec3 p =
            glm::dvec3(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)) *
                spacing -
            centre;
        const double r = glm::length(p);
        v->labels[i] = r >= kInner && r <= kOuter ? 1 : 0;
        if (with_intensity) {
          // A partial-volume wall: a one-voxel linear ramp across each of its two sides.
          const double a = std::clamp((kOuter - r) / ramp + 0.5, 0.0, 1.0);
          const double b = std::clamp((r - kInner) / ramp + 0.5, 0.0, 1.0);
          v->intensity[i] = static_cast<float>(1000.0 * a * b);
        }
      }
    }
  }
  return v;
}

Substance shell_substance() {
  Substance s;
  s.name = "shell";
  s.label = 1;
  s.colour = glm::vec3(0.9f, 0.8f, 0.7f);
  return s;
}

// A seeded oblique view and a cut through the centre, tilted up to about 27 degrees from
// facing the viewer, by a square polygon larger than the shell.
struct CutView {
  View view;
  ClipPolygon polygon;
  glm::dvec3 normal;
  glm::dvec3 axis;  // in the plane: the square's first side
};

// An axis in the plane of unit normal n.
glm::dvec3 plane_axis(const glm::dvec3& n) {
  return glm::normalize(
      glm::cross(n, std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
}

// A square 240 mm on a side (larger than any grid here) about p, of unit normal n, its first
// side along a (in the plane).
ClipPolygon plane_square(const glm::dvec3& p, const glm::dvec3& n, const glm::dvec3& a) {
  const glm::dvec3 b = glm::cross(n, a);
  const double e = 120.0;
  return ClipPolygon::from_plane_widget(p - e * a - e * b, p + e * a - e * b, p - e * a + e * b);
}

CutView cut_view(std::mt19937_64& rng, const Volume& volume) {
  CutView c;
  c.view = View::anterior(240, 240, 0.4);
  c.view.rotation = random_rotation(rng);
  const glm::dvec3 f = c.view.forward(), r = c.view.right(), d = c.view.down();
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  c.normal = glm::normalize(-f + u(rng) * r + u(rng) * d);
  c.axis = plane_axis(c.normal);
  c.polygon = plane_square(volume.center_world(), c.normal, c.axis);
  return c;
}

struct CutCount {
  long seen = 0;                 // pixels where the far wall is seen through the cut
  long black = 0;                // of those, showing nothing
  long far_wall = 0;             // of those, showing the far wall
  double depth_error_sum = 0.0;  // from the analytic inner sphere
};

// The distance along the ray p + t f (world mm, t >= 0) to the first voxel box with a nonzero
// label, by a 3D DDA over the grid (voxel i spans index [i - 0.5, i + 0.5]); -1 if none. The
// truth the data holds, independent of the renderer: a voxelised shell at 1/1/5 has gaps at
// its poles that no renderer should fill.
double first_voxel_hit(const Volume& v, const glm::dvec3& p, const glm::dvec3& f) {
  const glm::dmat3 to_index = glm::inverse(v.direction);
  const glm::dvec3 q0 = (to_index * (p - v.origin)) / v.spacing;
  const glm::dvec3 d = (to_index * f) / v.spacing;  // index units per mm
  // Clip the ray to the grid's box.
  double t0 = 0.0, t1 = 1e30;
  for (int a = 0; a < 3; ++a) {
    const double lo = -0.5, hi = static_cast<double>(v.dims[a]) - 0.5;
    if (std::abs(d[a]) < 1e-15) {
      if (q0[a] < lo || q0[a] >= hi) return -1.0;
      continue;
    }
    double ta = (lo - q0[a]) / d[a], tb = (hi - q0[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 >= t1) return -1.0;
  const glm::dvec3 q = q0 + (t0 + 1e-9) * d;
  std::int64_t cell[3];
  double t_next[3], t_step[3];
  int step[3];
  for (int a = 0; a < 3; ++a) {
    cell[a] = std::clamp(static_cast<std::int64_t>(std::floor(q[a] + 0.5)), std::int64_t{0},
                         v.dims[a] - 1);
    step[a] = d[a] > 0.0 ? 1 : -1;
    if (std::abs(d[a]) < 1e-15) {
      t_next[a] = t_step[a] = 1e30;
    } else {
      const double boundary = static_cast<double>(cell[a]) + 0.5 * step[a];
      t_next[a] = t0 + (boundary - q[a]) / d[a];
      t_step[a] = 1.0 / std::abs(d[a]);
    }
  }
  double t = t0;
  for (;;) {
    const std::size_t i =
        static_cast<std::size_t>(cell[0] + v.dims[0] * (cell[1] + v.dims[1] * cell[2]));
    if (v.labels[i] != 0) return t;
    const int a =
        t_next[0] < t_next[1] ? (t_next[0] < t_next[2] ? 0 : 2) : (t_next[1] < t_next[2] ? 1 : 2);
    t = t_next[a];
    cell[a] += step[a];
    if (cell[a] < 0 || cell[a] >= v.dims[a]) return -1.0;
    t_next[a] += t_step[a];
  }
}

// Over one frame, the pixels where the far wall is seen through the cut: the plane point lies
// in the hollow, more than a voxel from the inner wall (nearer, the cut may paint the wall),
// and the voxel data has a labelled voxel along the ray behind it (where a coarse grid has a
// gap in the wall, no renderer should show one). A pixel shows the far wall when its depth is
// within half a wall of the analytic inner sphere or of that voxel's entry, or between them.
void count_cut(const Frame& f, const CutView& c, const Volume& volume, CutCount& out) {
  const glm::dvec3 centre = volume.center_world();
  const double margin = std::max({volume.spacing.x, volume.spacing.y, volume.spacing.z});
  const double band = std::max(kWallHalfMm, 0.5 * margin);
  const glm::dvec3 fwd = c.view.forward();
  const double denom = glm::dot(fwd, c.normal);
  for (int y = 0; y < c.view.height; ++y) {
    for (int x = 0; x < c.view.width; ++x) {
      const glm::dvec3 o = centre +
                           c.view.right() * ((x + 0.5 - 0.5 * c.view.width) * c.view.pixel_mm) +
                           c.view.down() * ((y + 0.5 - 0.5 * c.view.height) * c.view.pixel_mm);
      const double t_plane = glm::dot(centre - o, c.normal) / denom;
      const glm::dvec3 p = o + t_plane * fwd;
      if (glm::length(p - centre) >= kInner - margin) continue;
      const double t_voxel = first_voxel_hit(volume, p, fwd);
      if (!(t_voxel > 0.0)) continue;
      // The ray leaves the inner sphere at its far root: |o + t f - centre| = kInner.
      const glm::dvec3 oc = o - centre;
      const double bq = glm::dot(oc, fwd);
      const double t_sphere = -bq + std::sqrt(bq * bq - (glm::dot(oc, oc) - kInner * kInner));
      const std::size_t px = static_cast<std::size_t>(y) * c.view.width + x;
      ++out.seen;
      if (f.substance[px] == Frame::kNoSubstance) {
        ++out.black;
        continue;
      }
      // View-space depth is measured from the volume's centre plane, as t is from o.
      const double depth = f.depth_mm[px];
      const double lo = std::min(t_sphere, t_plane + t_voxel) - band;
      const double hi = std::max(t_sphere, t_plane + t_voxel) + band;
      out.depth_error_sum += std::abs(depth - t_sphere);
      if (f.substance[px] == 0 && depth >= lo && depth <= hi) ++out.far_wall;
    }
  }
}

struct Spacing {
  const char* name;
  glm::dvec3 spacing;
  bool intensity;
  // The share of those pixels that must show the far wall's inner side within kWallHalfMm of
  // its depth: all but kMaxBlackShare, but at 1/1/8 with intensity 99.3 %, its measured
  // 99.396 % to a tenth (2026-12-24; 98.56 % while stage 4b trimmed): 8 mm slices place a 4 mm
  // wall's surface 1.08 mm off on average there, and some of it beyond the band.
  double min_far_share = 1.0 - kMaxBlackShare;
};

// CTest's name for each case (gtest_discover_tests appends the printed parameter): without
// this GoogleTest prints the struct's bytes, padding and the name's pointer included, so the
// registered names changed from one build to the next.
void PrintTo(const Spacing& s, std::ostream* os) {
  *os << s.name << (s.intensity ? " with intensity" : " label-only");
}

class BehindTheCut : public ::testing::TestWithParam<Spacing> {};

TEST_P(BehindTheCut, HollowShellShowsItsFarWall) {
  const Spacing& sp = GetParam();
  const auto volume = make_shell(sp.spacing, sp.intensity);
  Renderer renderer(volume, {shell_substance()});
  std::mt19937_64 rng(20261217);
  CutCount count;
  for (int k = 0; k < 8; ++k) {
    const CutView c = cut_view(rng, *volume);
    renderer.set_view(c.view);
    renderer.set_clip(c.polygon);
    count_cut(renderer.render(), c, *volume, count);
  }
  const double black = static_cast<double>(count.black) / static_cast<double>(count.seen);
  const double far = static_cast<double>(count.far_wall) / static_cast<double>(count.seen);
  std::printf(
      "shell %s%s, 8 views: %ld px see the far wall through the cut; %.3f%% black, %.2f%% the "
      "far wall's inner side; mean depth error %.3f mm\n",
      sp.name, sp.intensity ? " with intensity" : " label-only", count.seen, 100.0 * black,
      100.0 * far,
      count.depth_error_sum / static_cast<double>(std::max(1L, count.seen - count.black)));
  ASSERT_GT(count.seen, 8 * 10000);
  EXPECT_LE(black, kMaxBlackShare);
  EXPECT_GE(far, sp.min_far_share);
}

// Stage 4b on the 1/1/2.5 shell: what each change re-runs (docs/ARCHITECTURE.md, "Dirty
// stages").
TEST(BehindTheCutStages, RunOnlyWhenTheirInputsChange) {
  const auto volume = make_shell(glm::dvec3(1.0, 1.0, 2.5), true);
  Renderer renderer(volume, {shell_substance()});
  std::mt19937_64 rng(7);
  const CutView c = cut_view(rng, *volume);
  renderer.set_view(c.view);
  renderer.render();
  renderer.reset_stats();
  const auto runs = [&](Stage s) { return renderer.stats()[s].runs; };
  renderer.set_clip(c.polygon);
  renderer.render();
  EXPECT_EQ(runs(Stage::BehindCut), 1u);  // the cut opens onto the hollow
  EXPECT_EQ(runs(Stage::Projection), 0u);
  renderer.reset_stats();
  renderer.render();
  EXPECT_EQ(runs(Stage::BehindCut), 0u);
  // Colour and the cut's window are compositing's alone.
  Substance s = renderer.substances()[0];
  s.colour = glm::vec3(0.2f, 0.7f, 0.3f);
  s.center = 0.3f;
  renderer.set_substance(0, s);
  renderer.render();
  EXPECT_EQ(runs(Stage::BehindCut), 0u);
  EXPECT_EQ(runs(Stage::Compositing), 1u);
  renderer.reset_stats();
  // Shading changes the layer's shades; a moved plane and a new view its voxels.
  s.diffuse = 0.5f;
  renderer.set_substance(0, s);
  renderer.render();
  EXPECT_EQ(runs(Stage::Shading), 1u);
  EXPECT_EQ(runs(Stage::BehindCut), 1u);
  renderer.reset_stats();
  ClipPolygon moved = c.polygon;
  for (auto& v : moved.vertices) v += 3.0 * c.normal;
  renderer.set_clip(moved);
  renderer.render();
  EXPECT_EQ(runs(Stage::BehindCut), 1u);
  renderer.reset_stats();
  renderer.set_view(c.view.orbited(2.0, 0.0));
  renderer.render();
  EXPECT_EQ(runs(Stage::BehindCut), 1u);
  renderer.reset_stats();
  // Without the clip, or with the substance not permeable (the cut removes nothing of it),
  // the stage does not run.
  renderer.set_clip(std::nullopt);
  renderer.render();
  EXPECT_EQ(runs(Stage::BehindCut), 0u);
  renderer.set_clip(moved);
  s.permeable = false;
  renderer.set_substance(0, s);
  renderer.render();
  EXPECT_EQ(runs(Stage::BehindCut), 0u);
}

// A non-permeable shell is not cut: its near wall stays in front of the plane.
TEST(BehindTheCutStages, NonPermeableShellKeepsItsNearWall) {
  const auto volume = make_shell(glm::dvec3(1.0), false);
  Substance s = shell_substance();
  s.permeable = false;
  Renderer renderer(volume, {s});
  std::mt19937_64 rng(5);
  long seen = 0, near_wall = 0;
  for (int k = 0; k < 4; ++k) {
    const CutView c = cut_view(rng, *volume);
    renderer.set_view(c.view);
    renderer.set_clip(c.polygon);
    const Frame& f = renderer.render();
    const glm::dvec3 centre = volume->center_world();
    const glm::dvec3 fwd = c.view.forward();
    for (int y = 0; y < c.view.height; ++y) {
      for (int x = 0; x < c.view.width; ++x) {
        const glm::dvec3 o = centre +
                             c.view.right() * ((x + 0.5 - 0.5 * c.view.width) * c.view.pixel_mm) +
                             c.view.down() * ((y + 0.5 - 0.5 * c.view.height) * c.view.pixel_mm);
        const glm::dvec3 oc = o - centre;
        const double bq = glm::dot(oc, fwd);
        const double disc = bq * bq - (glm::dot(oc, oc) - kInner * kInner);
        if (disc <= 0.0) continue;  // rays through the hollow only
        const double t_plane = glm::dot(centre - o, c.normal) / glm::dot(fwd, c.normal);
        const std::size_t px = static_cast<std::size_t>(y) * c.view.width + x;
        ++seen;
        near_wall += f.substance[px] == 0 && f.depth_mm[px] < t_plane ? 1 : 0;
      }
    }
  }
  std::printf("non-permeable shell, 4 views: %ld px, %.3f%% show its near wall\n", seen,
              100.0 * static_cast<double>(near_wall) / static_cast<double>(seen));
  ASSERT_GT(seen, 4 * 10000);
  EXPECT_GE(static_cast<double>(near_wall) / static_cast<double>(seen), 1.0 - kMaxBlackShare);
}

// The layer behind the cut is bit-identical for any thread count, as every stage is.
// Renders four seeded cut views of `volume` with 1, 2 and 3 threads and expects the same
// colour, voxel and depth bits from each; returns the three renderers' stats.
std::vector<Stats> expect_same_bits_for_any_thread_count(std::shared_ptr<const Volume> volume,
                                                         const std::vector<Substance>& substances,
                                                         std::uint64_t seed) {
  std::vector<std::unique_ptr<Renderer>> renderers;
  for (int t : {1, 2, 3}) {
    RendererOptions o;
    o.threads = t;
    renderers.push_back(std::make_unique<Renderer>(volume, substances, o));
  }
  std::mt19937_64 rng(seed);
  for (int k = 0; k < 4; ++k) {
    const CutView c = cut_view(rng, *volume);
    std::vector<Frame> frames;
    for (auto& r : renderers) {
      r->set_view(c.view);
      r->set_clip(c.polygon);
      frames.push_back(r->render());
    }
    for (std::size_t i = 1; i < frames.size(); ++i) {
      expect_same_bits(frames[i], frames[0],
                       "view " + std::to_string(k) + ", renderer " + std::to_string(i));
    }
  }
  std::vector<Stats> stats;
  for (const auto& r : renderers) stats.push_back(r->stats());
  return stats;
}

TEST(BehindTheCutStages, BitIdenticalForAnyThreadCount) {
  const auto stats = expect_same_bits_for_any_thread_count(
      make_shell(glm::dvec3(1.0, 1.0, 2.5), true), {shell_substance()}, 3);
  EXPECT_GE(stats[0][Stage::BehindCut].runs, 1u);
}

// The same with the shell cut into octants, each its own substance: eight layers to build,
// enough that two and three threads build whole substances' layers in one parallel loop
// (renderer.cpp, run_behind_cut) while one thread builds them in turn.
TEST(BehindTheCutStages, ManySubstancesBitIdenticalForAnyThreadCount) {
  auto volume = make_shell(glm::dvec3(1.0), true);
  const glm::dvec3 centre = 0.5 * glm::dvec3(static_cast<double>(volume->dims[0] - 1),
                                             static_cast<double>(volume->dims[1] - 1),
                                             static_cast<double>(volume->dims[2] - 1));
  std::size_t i = 0;
  for (std::int64_t z = 0; z < volume->dims[2]; ++z) {
    for (std::int64_t y = 0; y < volume->dims[1]; ++y) {
      for (std::int64_t x = 0; x < volume->dims[0]; ++x, ++i) {
        if (volume->labels[i] == 0) continue;
        volume->labels[i] =
            static_cast<std::uint16_t>(1 + (static_cast<double>(x) > centre.x ? 1 : 0) +
                                       (static_cast<double>(y) > centre.y ? 2 : 0) +
                                       (static_cast<double>(z) > centre.z ? 4 : 0));
      }
    }
  }
  std::vector<Substance> octants;
  for (int k = 0; k < 8; ++k) {
    Substance s = shell_substance();
    s.name = "octant " + std::to_string(k + 1);
    s.label = static_cast<std::uint16_t>(k + 1);
    s.colour = glm::vec3(0.3f + 0.08f * static_cast<float>(k), 0.8f, 0.7f);
    octants.push_back(s);
  }
  const auto stats = expect_same_bits_for_any_thread_count(volume, octants, 5);
  // Every octant's front is cut somewhere in four views: most layers were built.
  EXPECT_GE(stats[1][Stage::BehindCut].runs, 8u);
}

// The scene of the fast-path test below, for cut view c: a hollow permeable shell H (label 1,
// make_shell's), inside it a non-permeable ball X (label 3) in a non-permeable shell S (label 2)
// wholly behind the plane, and a small permeable ball T (label 4) the plane passes through; an
// intensity of 100 per label plus x.
struct MixedCutScene {
  std::shared_ptr<Volume> volume;
  std::vector<Substance> substances;  // H, S, X, T
};

MixedCutScene mixed_cut_scene(const CutView& c, std::shared_ptr<Volume> v) {
  const glm::dvec3 o = v->center_world(), f = c.view.forward(), a = c.axis;
  // S and X about o + 14 f: at least 14 cos 27 = 12.5 mm behind the tilted plane, S's radius 10.
  const glm::dvec3 sx = o + 14.0 * f, t = o + 9.0 * a;
  v->intensity.assign(v->labels.size(), 0.0f);
  v->intensity_type = ScalarType::Float32;
  std::size_t i = 0;
  for (std::int64_t z = 0; z < v->dims[2]; ++z) {
    for (std::int64_t y = 0; y < v->dims[1]; ++y) {
      for (std::int64_t x = 0; x < v->dims[0]; ++x, ++i) {
        const glm::dvec3 p = v->index_to_world(glm::dvec3(x, y, z));
        const double rs = glm::length(p - sx);
        if (rs <= 6.0) {
          v->labels[i] = 3;  // X
        } else if (rs <= 10.0) {
          v->labels[i] = 2;  // S
        } else if (glm::length(p - t) <= 4.0) {
          v->labels[i] = 4;  // T
        }
        v->intensity[i] = static_cast<float>(100.0 * v->labels[i] + static_cast<double>(x));
      }
    }
  }
  std::vector<Substance> subs(4, shell_substance());
  const char* names[] = {"H", "S", "X", "T"};
  for (std::size_t j = 0; j < subs.size(); ++j) {
    subs[j].name = names[j];
    subs[j].label = static_cast<std::uint16_t>(j + 1);
    subs[j].colour = glm::vec3(0.2f + 0.2f * static_cast<float>(j), 0.7f, 0.5f);
    subs[j].permeable = j == 0 || j == 3;
  }
  return {v, subs};
}

// Compositing has a fast path for tiles the clip crosses where every substance present, and
// every cut it may paint, saturates a pixel alone (nearest_cut in
// bsr_core/src/compositing_stage.cpp): the nearest entry the cut leaves, or the cut itself.
// It must give the general front-to-back loop's bits. The scene puts a substance X that cannot
// be seen (non-permeable, inside a non-permeable shell S that lies wholly behind the plane)
// among the others: at opacity 0.5 it sends the tiles it covers down the general loop, at
// opacity 1 down the fast path, and nothing else differs. Those tiles hold a hollow permeable
// shell H, cut open (its far wall from its layer behind the cut), S seen through the cut with
// the cut open (no cut painted), and a small permeable ball T that the plane passes through
// (its cut painted with the intensity).
TEST(BehindTheCutStages, SaturatedCutFastPathGivesTheGeneralLoopsBits) {
  std::mt19937_64 rng(11);
  constexpr int kViews = 6;
  long cut_painted = 0, s_seen = 0, h_seen = 0;
  for (int k = 0; k < kViews; ++k) {
    auto v = make_shell(glm::dvec3(1.0), false);  // H: outer 40, inner 36, label 1
    const CutView c = cut_view(rng, *v);
    MixedCutScene scene = mixed_cut_scene(c, v);
    std::vector<Substance>& subs = scene.substances;
    Frame frames[2];
    for (int fast = 0; fast < 2; ++fast) {
      subs[2].opacity = fast ? 1.0f : 0.5f;
      Renderer r(v, subs);
      r.set_view(c.view);
      r.set_clip(c.polygon);
      frames[fast] = r.render();
    }
    const Frame& g = frames[0];
    const Frame& q = frames[1];
    expect_same_bits(g, q, "view " + std::to_string(k));
    for (std::size_t p = 0; p < g.substance.size(); ++p) {
      EXPECT_NE(g.substance[p], 2) << "X was seen at pixel " << p << ", view " << k;
      // The cut is painted grey (the windowed intensity); T's own surface is shaded in colour.
      cut_painted += g.substance[p] == 3 && g.rgba[p * 4] == g.rgba[p * 4 + 1] &&
                     g.rgba[p * 4 + 1] == g.rgba[p * 4 + 2];
      s_seen += g.substance[p] == 1;
      h_seen += g.substance[p] == 0;
    }
  }
  std::printf("over %d views: the cut through T painted on %ld pixels, S seen on %ld, H on %ld\n",
              kViews, cut_painted, s_seen, h_seen);
  // Each case the fast path decides is present (the counts are over all views).
  EXPECT_GT(cut_painted, 0);
  EXPECT_GT(s_seen, 0);
  EXPECT_GT(h_seen, 0);
}

// Stage 4b keeps each substance's layer from one clip move to the next in a view and finds
// again only what the move changed (bsr_core/src/cut_stage.cpp, build_behind_cut). A drag must
// give, at every step, the bits of a renderer that never saw the earlier steps: the plane
// going back and forth by a millimetre or less and by jumps, tilting, standing still, an
// opacity change that opens the cut through H and closes it again, and the clip taken away
// and brought back. The drag runs on one thread, the fresh renderers on two.
TEST(BehindTheCutStages, ADraggedPlaneGivesAFreshRenderersBits) {
  std::mt19937_64 rng(17);
  auto v = make_shell(glm::dvec3(1.0), false);
  const CutView c = cut_view(rng, *v);
  const MixedCutScene scene = mixed_cut_scene(c, v);
  const glm::dvec3 o = v->center_world();
  // cut_view()'s square about o + offset n, its normal tilted by `tilt` towards its axis.
  const auto polygon = [&](double offset, double tilt) {
    const glm::dvec3 n = glm::normalize(c.normal + tilt * c.axis);
    return plane_square(o + offset * n, n, plane_axis(n));
  };
  struct Step {
    double offset, tilt;
    float h_opacity;
    bool clip;
  };
  const Step steps[] = {
      {0, 0, 1, true},      {1, 0, 1, true},    {2, 0, 1, true},      {2.6, 0, 1, true},
      {3.5, 0, 1, true},    {2.5, 0, 1, true},  {1.8, 0, 1, true},    {-1, 0, 1, true},
      {-1, 0, 1, true},     {-6, 0, 1, true},   {-5.2, 0, 1, true},   {12, 0, 1, true},
      {11.5, 0, 1, true},   {4, 0.3, 1, true},  {3, 0.3, 1, true},    {3, 0.3, 0.5f, true},
      {2, 0.3, 0.5f, true}, {2, 0.3, 1, true},  {1, 0.3, 1, true},    {0, 0, 1, false},
      {-3, 0, 1, true},     {-2, 0.1, 1, true}, {-2.5, 0.1, 1, true}, {-1.5, 0.1, 1, true}};
  RendererOptions one;
  one.threads = 1;
  Renderer drag(scene.volume, scene.substances, one);
  drag.set_view(c.view);
  drag.render();
  drag.reset_stats();
  std::uint64_t fresh_voxels = 0;
  int k = 0;
  for (const Step& step : steps) {
    std::vector<Substance> subs = scene.substances;
    subs[0].opacity = step.h_opacity;
    const std::optional<ClipPolygon> clip =
        step.clip ? std::optional<ClipPolygon>(polygon(step.offset, step.tilt)) : std::nullopt;
    drag.set_substance(0, subs[0]);
    drag.set_clip(clip);
    const Frame& d = drag.render();
    RendererOptions two;
    two.threads = 2;
    Renderer fresh(scene.volume, subs, two);
    fresh.set_view(c.view);
    fresh.set_clip(clip);
    const Frame& f = fresh.render();
    fresh_voxels += fresh.stats().voxels_behind_cut;
    expect_same_bits(d, f, "step " + std::to_string(k));
    ++k;
  }
  const std::uint64_t drag_voxels = drag.stats().voxels_behind_cut;
  std::printf(
      "voxels splatted again behind the cut over %d steps: drag %llu, fresh renderers %llu\n", k,
      static_cast<unsigned long long>(drag_voxels), static_cast<unsigned long long>(fresh_voxels));
  EXPECT_GT(fresh_voxels, 0u);
  EXPECT_LT(drag_voxels, fresh_voxels);
}

INSTANTIATE_TEST_SUITE_P(Spacings, BehindTheCut,
                         ::testing::Values(Spacing{"0.5/0.5/0.5", glm::dvec3(0.5), false},
                                           Spacing{"1/1/1", glm::dvec3(1.0), false},
                                           Spacing{"1/1/1", glm::dvec3(1.0), true},
                                           Spacing{"1/1/2.5", glm::dvec3(1.0, 1.0, 2.5), false},
                                           Spacing{"1/1/2.5", glm::dvec3(1.0, 1.0, 2.5), true},
                                           Spacing{"1/1/5", glm::dvec3(1.0, 1.0, 5.0), false},
                                           Spacing{"1/1/5", glm::dvec3(1.0, 1.0, 5.0), true},
                                           Spacing{"1/1/8", glm::dvec3(1.0, 1.0, 8.0), false},
                                           Spacing{"1/1/8", glm::dvec3(1.0, 1.0, 8.0), true,
                                                   0.993}),
                         [](const ::testing::TestParamInfo<Spacing>& param) {
                           std::string n = param.param.name;
                           std::replace(n.begin(), n.end(), '/', '_');
                           std::replace(n.begin(), n.end(), '.', 'p');
                           return n + (param.param.intensity ? "_intensity" : "_labels");
                         });

}  // namespace
}  // namespace bsr::test
