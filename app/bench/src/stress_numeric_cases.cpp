// The stress suite's numerical cases: determinism across thread counts, compositing
// precision, extremes of size and spacing, and tracker input that is not a pose.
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
#include "bsr/renderer.hpp"
#include "bsr/shading.hpp"
#include "bsr_phantom/phantom.hpp"
#include "bsr_tracking/one_euro_filter.hpp"
#include "bsr_tracking/pose.hpp"
#include "stress_support.hpp"

namespace bsr::app {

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
  // Constant intensity: zero gradient everywhere inside. surface_stage.cpp falls back to the
  // substance's mask there, so the normals must be the label-only volume's, and finite.
  {
    const std::int64_t dims[3] = {40, 48, 44};
    phantom::Scene s = head(dims, glm::dvec3(4.0));
    auto v = std::make_shared<Volume>(*s.volume);
    std::fill(v->intensity.begin(), v->intensity.end(), 500.0f);
    auto labels_only = std::make_shared<Volume>(*s.volume);
    labels_only->intensity.clear();
    labels_only->intensity_type = ScalarType::None;
    RendererOptions ro;
    ro.output_normals = true;
    Renderer r(v, s.substances, ro);
    Renderer l(labels_only, s.substances, ro);
    const View view = View::anterior(96, 96, 2.0 * v->bounding_radius_mm() / 96);
    r.set_view(view);
    l.set_view(view);
    const Frame& f = r.render();
    const Frame& g = l.render();
    bool ok = frame_finite(f) && covered(f) > 0;
    std::size_t same_voxel = 0, differ = 0;
    for (std::size_t i = 0; i < f.pixel_count(); ++i) {
      if (f.substance[i] < 0) continue;
      ok = ok && std::isfinite(glm::length(f.normal[i]));
      if (f.voxel[i] != g.voxel[i]) continue;
      ++same_voxel;
      differ += f.normal[i] == g.normal[i] ? 0 : 1;
    }
    ok = ok && same_voxel > 0;
    rep.add("constant intensity: NaN normals or depths (0/1)", ok ? 0.0 : 1.0, "0", ok);
    rep.add("constant intensity: normals unlike the label-only volume's (px)",
            static_cast<double>(differ), "0", same_voxel > 0 && differ == 0);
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

}  // namespace bsr::app
