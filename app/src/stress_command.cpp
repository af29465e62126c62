#include "stress_command.hpp"

#include <sys/resource.h>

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
#include "bsr/phantom.hpp"
#include "bsr/renderer.hpp"
#include "bsr/shading.hpp"
#include "bsr_tracking/one_euro_filter.hpp"
#include "bsr_tracking/pose.hpp"
#include "statistics.hpp"

namespace bsr::app {

namespace {

constexpr double kPi = 3.14159265358979323846;

// One measured figure against its bound.
struct Row {
  std::string name;  // case: check
  double measured = 0.0;
  std::string bound;   // as the bound is stated (README, "Stress")
  std::string result;  // PASS, FAIL, SKIP
};

class Report {
 public:
  void add(const std::string& name, double measured, const std::string& bound, bool pass) {
    rows_.push_back({name, measured, bound, pass ? "PASS" : "FAIL"});
    print(rows_.back());
  }
  // A figure that explains others, with no bound of its own.
  void info(const std::string& name, double measured, const std::string& what) {
    rows_.push_back({name, measured, what, "INFO"});
    print(rows_.back());
  }
  void skip(const std::string& name, const std::string& why) {
    rows_.push_back({name, std::nan(""), why, "SKIP"});
    print(rows_.back());
  }
  bool failed() const {
    return std::any_of(rows_.begin(), rows_.end(), [](const Row& r) { return r.result == "FAIL"; });
  }
  std::string csv() const {
    std::ostringstream os;
    os << "case,measured,bound,result\n";
    for (const Row& r : rows_) {
      os << '"' << r.name << "\"," << (std::isnan(r.measured) ? std::string() : fmt(r.measured))
         << ",\"" << r.bound << "\"," << r.result << "\n";
    }
    return os.str();
  }

 private:
  static std::string fmt(double x) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
  }
  static void print(const Row& r) {
    std::printf("%-4s  %-62s %12s  (%s)\n", r.result.c_str(), r.name.c_str(),
                std::isnan(r.measured) ? "-" : fmt(r.measured).c_str(), r.bound.c_str());
    std::fflush(stdout);
  }
  std::vector<Row> rows_;
};

glm::dmat3 axis_angle(glm::dvec3 axis, double angle) {
  axis = glm::normalize(axis);
  const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
  const double x = axis.x, y = axis.y, z = axis.z;
  // Rows of the rotation; glm is column-major, so build the transpose and transpose it.
  return glm::transpose(glm::dmat3(t * x * x + c, t * x * y - s * z, t * x * z + s * y,
                                   t * x * y + s * z, t * y * y + c, t * y * z - s * x,
                                   t * x * z - s * y, t * y * z + s * x, t * z * z + c));
}

glm::dmat3 random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  glm::dvec4 q(n(rng), n(rng), n(rng), n(rng));
  q = glm::normalize(q);
  const double w = q.x, x = q.y, y = q.z, z = q.w;
  return glm::transpose(
      glm::dmat3(1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)));
}

double grey(const Frame& f, std::size_t i) {
  return 0.299 * f.rgba[4 * i] + 0.587 * f.rgba[4 * i + 1] + 0.114 * f.rgba[4 * i + 2];
}

double grey_rmse(const Frame& a, const Frame& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i) {
    const double d = grey(a, i) - grey(b, i);
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(a.pixel_count()));
}

bool frames_identical(const Frame& a, const Frame& b) {
  if (a.rgba != b.rgba || a.substance != b.substance || a.voxel != b.voxel) return false;
  for (std::size_t i = 0; i < a.depth_mm.size(); ++i) {
    const float x = a.depth_mm[i], y = b.depth_mm[i];
    if (!(x == y || (std::isinf(x) && std::isinf(y)))) return false;
  }
  return true;
}

bool frame_finite(const Frame& f) {
  return std::all_of(f.depth_mm.begin(), f.depth_mm.end(),
                     [](float d) { return !std::isnan(d) && d != -INFINITY; });
}

std::size_t covered(const Frame& f) {
  return static_cast<std::size_t>(
      std::count_if(f.substance.begin(), f.substance.end(), [](std::int32_t s) { return s >= 0; }));
}

phantom::Scene head(const std::int64_t dims[3], const glm::dvec3& spacing) {
  phantom::RasterOptions o;
  return phantom::make_head_scene(dims, spacing, o);
}

double fit_pixel(const Volume& v, int size) { return 2.0 * v.bounding_radius_mm() / size; }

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

// Pixels at least `r` pixels inside the truth's silhouette (square erosion).
std::vector<std::uint8_t> interior(const phantom::Truth& t, int r) {
  const int w = t.width, h = t.height;
  std::vector<std::uint8_t> in(t.substance.size(), 0);
  for (int y = r; y < h - r; ++y) {
    for (int x = r; x < w - r; ++x) {
      bool all = true;
      for (int dy = -r; dy <= r && all; ++dy) {
        for (int dx = -r; dx <= r && all; ++dx) {
          all = t.substance[static_cast<std::size_t>(y + dy) * static_cast<std::size_t>(w) +
                            static_cast<std::size_t>(x + dx)] >= 0;
        }
      }
      in[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] =
          all ? 1 : 0;
    }
  }
  return in;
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
          errors.push_back(std::acos(c) * 180.0 / kPi);
        }
      }
    }
    char name[64];
    std::snprintf(name, sizeof name, "anisotropy z/x %.1f, zoom 1-8x", ratio);
    rep.add(std::string(name) + ": hole pixels", static_cast<double>(holes), "0", holes == 0);
    const double mean = app::mean(errors), p95 = percentile(errors, 0.95);
    rep.add(std::string(name) + ": normal error mean, deg (ZH 3x3x3)", mean, "< 3", mean < 3.0);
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
      errors.push_back(std::acos(c) * 180.0 / kPi);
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

// 4. Determinism.
void determinism(Report& rep, bool quick) {
  const std::int64_t dims[3] = {80, 96, 88};
  const phantom::Scene s = head(dims, glm::dvec3(2.0));
  const View view = View::anterior(160, 160, fit_pixel(*s.volume, 160)).orbited(40, -20);
  RendererOptions one;
  one.threads = 1;
  RendererOptions two;
  two.threads = 2;
  Renderer r1(s.volume, s.substances, one);
  Renderer r2(s.volume, s.substances, two);
  r1.set_view(view);
  r2.set_view(view);
  const Frame a = r1.render();
  std::size_t differing = frames_identical(a, r2.render()) ? 0 : 1;
  const int repeats = quick ? 20 : 100;
  for (int k = 0; k < repeats; ++k) {
    Renderer fresh(s.volume, s.substances, k % 2 ? one : two);
    fresh.set_view(view);
    differing += frames_identical(a, fresh.render()) ? 0 : 1;
  }
  rep.add("determinism: 1 vs 2 threads and " + std::to_string(repeats) +
              " fresh renders: frames not bit-identical",
          static_cast<double>(differing), "0", differing == 0);
}

// 5. Compositing precision: eight slabs across the view, each seen face on, so every
// pixel composites all eight layers with a known shade (cos 1, no attenuation).
void compositing_precision(Report& rep) {
  auto vol = std::make_shared<Volume>();
  vol->dims[0] = 40;
  vol->dims[1] = 8 * 4 + 4;
  vol->dims[2] = 40;
  vol->labels.assign(static_cast<std::size_t>(vol->voxel_count()), 0);
  for (std::int64_t k = 0; k < 40; ++k) {
    for (std::int64_t j = 2; j < 34; ++j) {
      for (std::int64_t i = 0; i < 40; ++i) {
        vol->labels[static_cast<std::size_t>(i + 40 * (j + vol->dims[1] * k))] =
            static_cast<std::uint16_t>(1 + (j - 2) / 4);
      }
    }
  }
  const float opacities[8] = {0.001f, 0.999f, 0.01f, 0.99f, 0.5f, 0.002f, 0.998f, 0.3f};
  std::vector<Substance> subs(8);
  for (int i = 0; i < 8; ++i) {
    subs[i].name = "slab " + std::to_string(i + 1);
    subs[i].label = static_cast<std::uint16_t>(i + 1);
    subs[i].opacity = opacities[i];
    const auto fi = static_cast<float>(i);
    subs[i].colour = {0.2f + 0.1f * fi, 0.9f - 0.1f * fi, 0.5f};
  }
  Light light;
  light.attenuation = false;
  const View view = View::anterior(64, 64, 0.4);  // looking along +y: slab 1 in front
  auto render_with = [&](int visible) {
    std::vector<Substance> s = subs;
    for (int i = visible; i < 8; ++i) s[i].visible = false;
    Renderer r(vol, s);
    r.set_light(light);
    r.set_view(view);
    return r.render();
  };
  double worst = 0.0;
  int previous_alpha = -1;
  bool monotone = true, bounded = true;
  for (int visible = 1; visible <= 8; ++visible) {
    const Frame f = render_with(visible);
    // The double reference, eqs. 9-10 with eq. 8 at G.S = 1.
    double ref[3] = {0, 0, 0}, alpha = 0.0;
    for (int i = 0; i < visible; ++i) {
      const double shade = subs[i].ambient + (subs[i].diffuse + subs[i].specular);
      const double t = 1.0 - alpha;
      for (int c = 0; c < 3; ++c) ref[c] += t * subs[i].opacity * shade * subs[i].colour[c];
      alpha += t * subs[i].opacity;
    }
    // The centre pixel sees every slab face on, away from the grid's edges.
    const std::size_t p = static_cast<std::size_t>(32 * 64 + 32);
    for (int c = 0; c < 3; ++c) {
      const double expected = 255.0 * std::clamp(ref[c], 0.0, 1.0);
      worst = std::max(worst, std::abs(f.rgba[4 * p + c] - expected));
    }
    const int a = f.rgba[4 * p + 3];
    monotone = monotone && a >= previous_alpha;
    bounded = bounded && a <= 255 && std::abs(a - 255.0 * alpha) <= 0.5 + 1e-3;
    previous_alpha = a;
  }
  // The 8-bit output itself rounds to the nearest level: 0.5 is its own error.
  rep.add("compositing 8 slabs, opacity 0.001-0.999: max difference, 8-bit levels", worst, "<= 0.5",
          worst <= 0.5 + 1e-3);
  rep.add("compositing: accumulated opacity monotone and <= 1 (0/1)",
          monotone && bounded ? 0.0 : 1.0, "0", monotone && bounded);
}

// 6. Extremes.
void extremes(Report& rep, bool quick) {
  auto solid = [](std::int64_t nx, std::int64_t ny, std::int64_t nz) {
    auto v = std::make_shared<Volume>();
    v->dims[0] = nx;
    v->dims[1] = ny;
    v->dims[2] = nz;
    v->labels.assign(static_cast<std::size_t>(v->voxel_count()), 1);
    return v;
  };
  std::vector<Substance> one(1);
  one[0].name = "solid";
  one[0].label = 1;
  for (const auto& d :
       std::vector<std::array<std::int64_t, 3>>{{1, 1, 1}, {2, 2, 2}, {1, 512, 512}}) {
    auto v = solid(d[0], d[1], d[2]);
    Renderer r(v, one);
    r.set_view(View::anterior(128, 128, 2.0 * v->bounding_radius_mm() / 128).orbited(30, 20));
    const Frame& f = r.render();
    const bool ok = frame_finite(f) && covered(f) > 0;
    rep.add("extreme grid " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" +
                std::to_string(d[2]) + ": drawn, finite (0/1)",
            ok ? 0.0 : 1.0, "0", ok);
  }
  // 4000 substances in uint16 labels.
  {
    auto v = std::make_shared<Volume>();
    v->dims[0] = 80;
    v->dims[1] = 4;
    v->dims[2] = 200;
    v->labels.resize(static_cast<std::size_t>(v->voxel_count()));
    for (std::int64_t k = 0; k < 200; ++k) {
      for (std::int64_t j = 0; j < 4; ++j) {
        for (std::int64_t i = 0; i < 80; ++i) {
          v->labels[static_cast<std::size_t>(i + 80 * (j + 4 * k))] =
              static_cast<std::uint16_t>(1 + i / 2 + 40 * (k / 2));
        }
      }
    }
    std::vector<Substance> subs(4000);
    for (std::size_t i = 0; i < subs.size(); ++i) {
      subs[i].name = std::to_string(i + 1);
      subs[i].label = static_cast<std::uint16_t>(i + 1);
    }
    Renderer r(v, subs);
    r.set_view(View::anterior(320, 800, 0.25));
    const Frame& f = r.render();
    std::vector<std::uint8_t> seen(subs.size(), 0);
    for (std::int32_t s : f.substance) {
      if (s >= 0) seen[static_cast<std::size_t>(s)] = 1;
    }
    const auto shown = static_cast<double>(std::count(seen.begin(), seen.end(), 1));
    rep.add("4000 substances in uint16 labels: substances drawn", shown, "4000", shown == 4000);
  }
  // Constant intensity: zero gradient everywhere inside.
  {
    const std::int64_t dims[3] = {40, 48, 44};
    phantom::Scene s = head(dims, glm::dvec3(4.0));
    auto v = std::make_shared<Volume>(*s.volume);
    std::fill(v->intensity.begin(), v->intensity.end(), 500.0f);
    RendererOptions ro;
    ro.output_normals = true;
    Renderer r(v, s.substances, ro);
    r.set_view(View::anterior(96, 96, 2.0 * v->bounding_radius_mm() / 96));
    const Frame& f = r.render();
    bool ok = frame_finite(f) && covered(f) > 0;
    for (std::size_t i = 0; i < f.pixel_count(); ++i) {
      if (f.substance[i] >= 0) ok = ok && std::isfinite(glm::length(f.normal[i]));
    }
    rep.add("constant intensity: NaN normals or depths (0/1)", ok ? 0.0 : 1.0, "0", ok);
  }
  // Origin at 1e5 mm: the same frame as at the origin.
  {
    const std::int64_t dims[3] = {60, 72, 66};
    phantom::Scene s = head(dims, glm::dvec3(3.0));
    auto far = std::make_shared<Volume>(*s.volume);
    far->origin += glm::dvec3(1e5, -1e5, 1e5);
    const View view = View::anterior(128, 128, fit_pixel(*s.volume, 128)).orbited(20, 10);
    Renderer a(s.volume, s.substances), b(far, s.substances);
    a.set_view(view);
    b.set_view(view);
    const Frame fa = a.render();
    const Frame& fb = b.render();
    double worst = 0.0;
    std::size_t mismatch = 0;
    for (std::size_t i = 0; i < fa.pixel_count(); ++i) {
      if (fa.substance[i] != fb.substance[i]) ++mismatch;
      if (std::isfinite(fa.depth_mm[i]) && std::isfinite(fb.depth_mm[i])) {
        worst = std::max(worst, std::abs(static_cast<double>(fa.depth_mm[i] - fb.depth_mm[i])));
      }
    }
    rep.add("origin at 1e5 mm: largest depth change, mm", worst, "<= 0.01 mm", worst <= 0.01);
    rep.add("origin at 1e5 mm: pixels with another substance", static_cast<double>(mismatch), "0",
            mismatch == 0);
  }
  // Spacing 0.01 mm and 50 mm.
  for (const double sp : {0.01, 50.0}) {
    const std::int64_t dims[3] = {40, 48, 44};
    const phantom::Scene s = head(dims, glm::dvec3(sp));
    Renderer r(s.volume, s.substances);
    r.set_view(View::anterior(96, 96, fit_pixel(*s.volume, 96)).orbited(30, 20));
    const Frame& f = r.render();
    const bool ok = frame_finite(f) && covered(f) > 96 * 96 / 8;
    char name[64];
    std::snprintf(name, sizeof name, "spacing %g mm: drawn, finite (0/1)", sp);
    rep.add(name, ok ? 0.0 : 1.0, "0", ok);
  }
  // The 1024x1024x300 phantom within 4 GiB (peak resident memory of this process).
  if (quick) {
    rep.skip("1024x1024x300 phantom: peak memory, GiB", "--quick leaves it out");
  } else {
    const std::int64_t dims[3] = {1024, 1024, 300};
    {
      const phantom::Scene s = head(dims, glm::dvec3(0.25, 0.25, 0.8));
      Renderer r(s.volume, s.substances);
      r.set_view(View::anterior(512, 512, fit_pixel(*s.volume, 512)).orbited(30, 20));
      const Frame& f = r.render();
      if (covered(f) == 0) rep.add("1024x1024x300 phantom: drawn (0/1)", 1.0, "0", false);
    }
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const double gib = static_cast<double>(u.ru_maxrss) / (1024.0 * 1024.0);  // ru_maxrss: KiB
    rep.add("1024x1024x300 phantom: peak memory, GiB", gib, "< 4 GiB", gib < 4.0);
  }
}

// 7. Tracker input: what the tracking layer promises for poses that are not poses.
void tracker_input(Report& rep) {
  using tracking::PoseStatus;
  const glm::dmat4 good = [] {
    glm::dmat4 m(glm::mat3_cast(glm::angleAxis(0.7, glm::normalize(glm::dvec3(1, -2, 0.5)))));
    m[3] = glm::dvec4(10.0, -20.0, 30.0, 1.0);
    return m;
  }();
  struct Case {
    const char* name;
    glm::dmat4 m;
    PoseStatus expected;
  };
  glm::dmat4 nan = good, inf = good, reflected = good, drifted = good, sheared = good;
  nan[2][1] = std::nan("");
  inf[3][2] = INFINITY;
  reflected[1] = -reflected[1];
  drifted[0] *= 1.0 + 1e-4;
  drifted[2] += 1e-4 * drifted[1];
  sheared[0] += 0.3 * sheared[2];
  const Case cases[] = {{"NaN entry", nan, PoseStatus::Refused},
                        {"infinite entry", inf, PoseStatus::Refused},
                        {"reflected (det < 0)", reflected, PoseStatus::Refused},
                        {"non-orthonormal by 1e-4 (drift)", drifted, PoseStatus::Repaired},
                        {"non-orthonormal by 0.3 (shear)", sheared, PoseStatus::Refused}};
  std::size_t wrong = 0;
  double repaired_error = 0.0;
  for (const Case& c : cases) {
    const tracking::Pose p = tracking::pose_from_matrix(c.m, 0.0);
    if (p.status != c.expected) ++wrong;
    if (p.status == PoseStatus::Repaired) {
      repaired_error = std::max(repaired_error, orthogonality_error(glm::dmat3(p.matrix())));
    }
  }
  rep.add("tracker input: NaN, inf, reflected, sheared refused; drift repaired (wrong of 5)",
          static_cast<double>(wrong), "0", wrong == 0);
  rep.add("tracker input: repaired rotation's orthogonality error", repaired_error, "< 1e-12",
          repaired_error < 1e-12);
  // Never applied: a refused pose passes the filter without touching its state.
  tracking::OneEuroPoseFilter a, b;
  const tracking::Pose p0 = tracking::pose_from_matrix(good, 0.0);
  glm::dmat4 later = good;
  later[3][0] += 5.0;
  const tracking::Pose p1 = tracking::pose_from_matrix(later, 0.01);
  a.filter(p0);
  b.filter(p0);
  const tracking::Pose bad = tracking::pose_from_matrix(nan, 0.005);
  const tracking::Pose passed = b.filter(bad);
  const glm::dvec3 ta = a.filter(p1).translation, tb = b.filter(p1).translation;
  const bool untouched = passed.status == PoseStatus::Refused && ta == tb;
  rep.add("tracker input: a refused pose leaves the filter's estimate unchanged (0/1)",
          untouched ? 0.0 : 1.0, "0", untouched);
}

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
