#include "stress_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "atomic_file.hpp"
#include "bsr/error.hpp"
#include "bsr/gradient.hpp"
#include "bsr/renderer.hpp"
#include "bsr/shading.hpp"
#include "bsr_phantom/phantom.hpp"
#include "bsr_tracking/one_euro_filter.hpp"
#include "bsr_tracking/pose.hpp"
#include "stress_support.hpp"
#include "validation/rotations.hpp"
#include "validation/statistics.hpp"
#include "validation/truth_errors.hpp"

namespace bsr::app {

using validation::interior;
using validation::mean;
using validation::percentile;
using validation::random_rotation;

// 1. Rotation drift.
void rotation_drift(Report& rep, bool quick) {
  const std::int64_t dims[3] = {90, 110, 100};
  const phantom::Scene s = head(dims, glm::dvec3(2.0));
  const glm::dvec3 axis = glm::normalize(glm::dvec3(0.3, -0.8, 0.5));
  for (const long long steps : {100000LL, quick ? 1000000LL : 10000000LL}) {
    // Each step turns 10 radians / steps, so both runs end 10 radians round.
    const double step = 10.0 / static_cast<double>(steps);
    const glm::dmat3 inc = axis_angle(axis, step);
    glm::dmat3 r = View::anterior(1, 1, 1.0).rotation;
    const glm::dmat3 start = r;
    double worst = 0.0;
    for (long long k = 0; k < steps; ++k) {
      // As an interactive rotation composes: one increment, then re-orthonormalise (polar).
      r = orthonormalize(inc * r);
      if ((k & 1023) == 0) worst = std::max(worst, orthogonality_error(r));
    }
    worst = std::max(worst, orthogonality_error(r));
    const std::string n = std::to_string(steps);
    rep.add("rotation drift " + n + ": orthogonality error", worst, "< 1e-6", worst < 1e-6);
    const glm::dmat3 net = axis_angle(axis, 10.0) * start;
    View a = View::anterior(192, 192, fit_pixel(*s.volume, 192));
    View b = a;
    a.rotation = r;
    b.rotation = net;
    // Screen displacement of the grid's corners between the drifted and the exact rotation.
    double px = 0.0;
    const Volume& v = *s.volume;
    for (int c = 0; c < 8; ++c) {
      glm::dvec3 ijk(-0.5);
      for (int ax = 0; ax < 3; ++ax) {
        if (c & (1 << ax)) ijk[ax] = static_cast<double>(v.dims[ax]) - 0.5;
      }
      const glm::dvec3 w = v.index_to_world(ijk) - v.center_world();
      const glm::dvec3 d = (a.rotation - b.rotation) * w / a.pixel_mm;
      px = std::max(px, std::hypot(d.x, d.y));
    }
    rep.add("rotation drift " + n + ": corner displacement, px", px, "<= 1 px", px <= 1.0);
    Renderer ra(s.volume, s.substances), rb(s.volume, s.substances);
    ra.set_view(a);
    rb.set_view(b);
    const double rmse = grey_rmse(ra.render(), rb.render());
    rep.add("rotation drift " + n + ": frame grey RMSE vs net rotation", rmse, "<= 1 level",
            rmse <= 1.0);
  }
}

// 2. Anisotropy and zoom.
void anisotropy_and_zoom(Report& rep, bool quick) {
  const int views = quick ? 12 : 50;
  for (const double ratio : {1.0, 2.5, 5.0, 8.0}) {
    // The built-in phantom's own grid (180x220x200 at 1 mm), its z spacing stretched.
    const glm::dvec3 spacing(1.0, 1.0, ratio);
    const std::int64_t dims[3] = {180, 220, std::max<std::int64_t>(8, std::llround(200.0 / ratio))};
    const phantom::Scene s = head(dims, spacing);
    RendererOptions ro;
    ro.output_normals = true;
    Renderer r(s.volume, s.substances, ro);
    std::mt19937_64 rng(static_cast<std::uint64_t>(ratio * 1000));
    std::uniform_real_distribution<double> zoom_d(1.0, 8.0);
    std::size_t holes = 0;
    std::vector<double> errors;
    for (int k = 0; k < views; ++k) {
      const double zoom = k == 0 ? 8.0 : zoom_d(rng);
      View v = View::anterior(128, 128, fit_pixel(*s.volume, 128) / zoom);
      v.rotation = random_rotation(rng);
      r.set_view(v);
      const Frame& f = r.render();
      const phantom::Truth t = s.phantom.trace(*s.volume, s.substances, v, Light{}, std::nullopt);
      // A hole: no substance drawn where the true surface is more than a voxel inside the
      // silhouette (the voxel staircase may differ from the smooth truth by up to a voxel).
      const int margin =
          static_cast<int>(std::ceil(std::max({spacing.x, spacing.y, spacing.z}) / v.pixel_mm)) + 1;
      const auto in = interior(t, margin);
      for (std::size_t i = 0; i < f.pixel_count(); ++i) {
        if (!in[i]) continue;
        if (f.substance[i] < 0) ++holes;
        if (f.substance[i] == t.substance[i]) {
          const double c = std::clamp(static_cast<double>(glm::dot(glm::normalize(f.normal[i]),
                                                                   glm::normalize(t.normal[i]))),
                                      -1.0, 1.0);
          errors.push_back(std::acos(c) * 180.0 / kStressPi);
        }
      }
    }
    char name[64];
    std::snprintf(name, sizeof name, "anisotropy z/x %.1f, zoom 1-8x", ratio);
    rep.add(std::string(name) + ": hole pixels", static_cast<double>(holes), "0", holes == 0);
    const double mean = app::mean(errors), p95 = percentile(errors, 0.95);
    rep.add(std::string(name) + ": normal error mean, deg", mean, "< 3", mean < 3.0);
    rep.add(std::string(name) + ": normal error 95th, deg", p95, "< 7", p95 < 7.0);
  }
}

// What the grid itself allows: ZH 3x3x3 on exactly box-sampled planes (each voxel the
// fraction of its box inside, as the phantom's partial-volume rasterisation gives for a
// planar boundary), random orientations and offsets through the centre voxel. No rendering,
// no curvature, no noise: the error left is the operator's on that grid. Where slices are
// h_z apart, the z difference spans 2 h_z across an edge whose ramp is only about
// h_z |n_z| + h_x |n_x| + h_y |n_y| wide, so it saturates and the z component comes out short:
// the figures below are the floor under the anisotropy case's normal error.
void planar_floor(Report& rep, bool quick) {
  for (const double ratio : {1.0, 2.5, 5.0, 8.0}) {
    const glm::dvec3 spacing(1.0, 1.0, ratio);
    Volume v;
    v.dims[0] = v.dims[1] = v.dims[2] = 5;
    v.spacing = spacing;
    v.labels.assign(125, 1);
    v.intensity_type = ScalarType::Float32;
    v.intensity.assign(125, 0.0f);
    std::mt19937_64 rng(static_cast<std::uint64_t>(ratio * 100));
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    constexpr int kSub = 10;  // sub-samples per axis: fractions to 1/1000
    std::vector<double> errors;
    const int planes = quick ? 300 : 2000;
    const glm::dvec3 centre = v.index_to_world(glm::dvec3(2.0));
    for (int n = 0; n < planes; ++n) {
      const glm::dvec3 normal = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
      // Through the centre voxel's box: offset within its half-extent along the normal.
      const double reach = 0.5 * glm::dot(glm::abs(normal), spacing);
      const double d = 2.0 * reach * u(rng);
      for (std::int64_t k = 0; k < 5; ++k) {
        for (std::int64_t j = 0; j < 5; ++j) {
          for (std::int64_t i = 0; i < 5; ++i) {
            int inside = 0;
            for (int c = 0; c < kSub; ++c) {
              for (int b = 0; b < kSub; ++b) {
                for (int a = 0; a < kSub; ++a) {
                  const glm::dvec3 idx(static_cast<double>(i) + (a + 0.5) / kSub - 0.5,
                                       static_cast<double>(j) + (b + 0.5) / kSub - 0.5,
                                       static_cast<double>(k) + (c + 0.5) / kSub - 0.5);
                  inside += glm::dot(normal, v.index_to_world(idx) - centre) < d ? 1 : 0;
                }
              }
            }
            v.intensity[static_cast<std::size_t>((k * 5 + j) * 5 + i)] =
                static_cast<float>(inside) / (kSub * kSub * kSub);
          }
        }
      }
      const glm::dvec3 grad = intensity_gradient(v, 2, 2, 2, SurfaceCharacter::Normal);
      if (!(glm::length(grad) > 0.0)) continue;
      // Inside is bright, so the gradient points against the outward normal.
      const double c = std::clamp(glm::dot(-glm::normalize(grad), normal), -1.0, 1.0);
      errors.push_back(std::acos(c) * 180.0 / kStressPi);
    }
    const double mean = app::mean(errors), p95 = percentile(errors, 0.95);
    char name[96];
    std::snprintf(name, sizeof name, "grid floor z/x %.1f: ZH 3x3x3 on exact planes, mean deg",
                  ratio);
    rep.info(name, mean, "the operator's own error on this grid");
    std::snprintf(name, sizeof name, "grid floor z/x %.1f: ZH 3x3x3 on exact planes, 95th deg",
                  ratio);
    rep.info(name, p95, "the operator's own error on this grid");
  }
}

// 3. Degenerate clip polygons.
void degenerate_clips(Report& rep) {
  const std::int64_t dims[3] = {80, 96, 88};
  const phantom::Scene s = head(dims, glm::dvec3(2.0));
  const Volume& vol = *s.volume;
  Renderer r(s.volume, s.substances);
  const View view = View::anterior(160, 160, fit_pixel(vol, 160)).orbited(25, 15);
  r.set_view(view);
  r.set_clip(std::nullopt);
  const Frame unclipped = r.render();
  const glm::dvec3 c = vol.center_world();
  const double big = vol.bounding_radius_mm() * 2.0;
  auto coronal = [&](double y, double half) {
    return ClipPolygon::from_plane_widget(c + glm::dvec3(-half, y, -half),
                                          c + glm::dvec3(half, y, -half),
                                          c + glm::dvec3(-half, y, half));
  };
  // Each: it is refused with a bsr::Error or renders without NaN; never a crash.
  struct Case {
    const char* name;
    std::function<ClipPolygon()> make;
  };
  const glm::dvec3 nan(std::nan(""), 0.0, 0.0);
  const Case cases[] = {
      {"zero-length", [&] { return ClipPolygon::from_plane_widget(c, c, c); }},
      {"1e-12 mm sides", [&] { return coronal(0.0, 1e-12); }},
      {"NaN vertex",
       [&] { return ClipPolygon::from_plane_widget(c + nan, c, c + glm::dvec3(0, 0, 1)); }},
      {"edge-on to the view",
       [&] {
         const glm::dvec3 a = c - big * view.right(), b = c + big * view.right();
         return ClipPolygon::from_plane_widget(a - big * view.forward(), b - big * view.forward(),
                                               a + big * view.forward());
       }},
      {"through voxel centres", [&] { return coronal(0.0, big); }},
      {"on a volume face",
       [&] {
         const double y = vol.index_to_world(glm::dvec3(0, -0.5, 0)).y - c.y;
         return coronal(y, big);
       }},
  };
  std::size_t bad = 0, refused = 0;
  for (const Case& k : cases) {
    try {
      r.set_clip(k.make());
      if (!frame_finite(r.render())) ++bad;
    } catch (const Error&) {
      ++refused;  // a clear refusal is the promised outcome for a polygon that is no polygon
    }
  }
  rep.add("degenerate clips: frames with NaN or crashes (of 6)", static_cast<double>(bad), "0",
          bad == 0);
  std::printf("      (%zu of the 6 were refused with a clear error; the rest rendered)\n", refused);
  // Outside the volume: the unclipped frame, exactly.
  r.set_clip(coronal(-3.0 * vol.bounding_radius_mm(), big));
  const bool same = frames_identical(r.render(), unclipped);
  rep.add("clip outside the volume: frame differs from unclipped (0/1)", same ? 0.0 : 1.0, "0",
          same);
  // Nudging by +-1e-6 mm: at most one voxel layer changes.
  const double y0 = 0.5 * vol.spacing.y;  // a voxel face: the most sensitive place
  r.set_clip(coronal(y0, big));
  const Frame base = r.render();
  double worst_layers = 0.0;
  for (const double d : {-1e-6, 1e-6}) {
    r.set_clip(coronal(y0 + d, big));
    const Frame& f = r.render();
    for (std::size_t i = 0; i < f.pixel_count(); ++i) {
      const float a = base.depth_mm[i], b = f.depth_mm[i];
      if (std::isinf(a) || std::isinf(b) || a == b) continue;
      worst_layers = std::max(worst_layers, std::abs(static_cast<double>(a - b)) / vol.spacing.y);
    }
  }
  rep.add("clip nudged +-1e-6 mm: largest depth change, voxel layers", worst_layers, "<= 1",
          worst_layers <= 1.0 + 1e-6);
}

namespace {

struct StressOptions {
  std::string out_dir;
  bool quick = false;
};

int run_stress(const StressOptions& o) {
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw Error(o.out_dir + ": cannot create the output folder: " + ec.message());
  Report rep;
  const auto t0 = std::chrono::steady_clock::now();
  rotation_drift(rep, o.quick);
  anisotropy_and_zoom(rep, o.quick);
  planar_floor(rep, o.quick);
  degenerate_clips(rep);
  determinism(rep, o.quick);
  compositing_precision(rep);
  extremes(rep, o.quick);
  tracker_input(rep);
  const std::string csv = (std::filesystem::path(o.out_dir) / "stress.csv").string();
  write_file_atomically(csv, rep.csv());
  std::printf("wrote %s in %.0f s; %s\n", csv.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              rep.failed() ? "some checks FAILED" : "no check failed");
  return rep.failed() ? 1 : 0;
}

}  // namespace

void add_stress_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<StressOptions>();
  CLI::App* cmd =
      app.add_subcommand("stress", "The numerical stability suite: PASS/FAIL per check");
  cmd->add_option("--out-dir", opts->out_dir, "Folder for stress.csv")->required();
  cmd->add_flag("--quick", opts->quick,
                "Fewer steps and views, no 1024x1024x300 phantom (for quick checks)");
  cmd->callback([opts, &exit_code] { exit_code = run_stress(*opts); });
}

}  // namespace bsr::app
