// The analytic phantoms (the head, the gyrified cortex): rasterisation and exact ray casting
// of nested ellipsoids, folded or not.
#include "bsr_phantom/phantom.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "bsr/error.hpp"
#include "bsr/shading.hpp"  // apply_window (the cut's center/window)

namespace bsr::phantom {

double Ellipsoid::implicit(const glm::dvec3& x) const {
  const glm::dvec3 l = (glm::transpose(axes) * (x - centre)) / radii;
  return glm::length(l);
}

glm::dvec3 Ellipsoid::implicit_gradient(const glm::dvec3& x) const {
  // f = |M (x - c)|, M = diag(1/r) A^T  =>  grad f = M^T M (x - c) / f.
  const glm::dvec3 l = (glm::transpose(axes) * (x - centre)) / radii;
  const double f = glm::length(l);
  if (f == 0.0) return {0, 0, 0};
  return axes * (l / radii) / f;
}

bool Ellipsoid::intersect(const glm::dvec3& o, const glm::dvec3& d, double& t0, double& t1) const {
  const glm::dvec3 oo = (glm::transpose(axes) * (o - centre)) / radii;
  const glm::dvec3 dd = (glm::transpose(axes) * d) / radii;
  const double a = glm::dot(dd, dd);
  const double b = glm::dot(oo, dd);
  const double c = glm::dot(oo, oo) - 1.0;
  const double disc = b * b - a * c;
  if (!(disc > 0.0) || a == 0.0) return false;
  const double s = std::sqrt(disc);
  // Numerically stable roots (no cancellation when b dominates).
  const double q = -(b + std::copysign(s, b));
  const double r0 = q / a;
  const double r1 = q != 0.0 ? c / q : -b / a;
  t0 = std::min(r0, r1);
  t1 = std::max(r0, r1);
  return true;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// w(u) of Fold, and its gradient with respect to u in `grad` when given.
double fold_w(const Fold& f, const glm::dvec3& u, glm::dvec3* grad) {
  const double kp = f.frequency * kPi;
  const double sx = std::sin(kp * u.x), sy = std::sin(kp * u.y), sz = std::sin(kp * u.z);
  if (grad != nullptr) {
    *grad = kp * glm::dvec3(std::cos(kp * u.x) * sy * sz, sx * std::cos(kp * u.y) * sz,
                            sx * sy * std::cos(kp * u.z));
  }
  return sx * sy * sz;
}

glm::dvec3 unit_frame(const Ellipsoid& e, const glm::dvec3& x) {
  return (glm::transpose(e.axes) * (x - e.centre)) / e.radii;
}

}  // namespace

double Shape::implicit(const glm::dvec3& x) const {
  if (fold.amplitude == 0.0) return ellipsoid.implicit(x);
  const glm::dvec3 l = unit_frame(ellipsoid, x);
  const double e = glm::length(l);
  if (e == 0.0) return 0.0;
  return e * (1.0 + fold.amplitude * fold_w(fold, l / e, nullptr));
}

glm::dvec3 Shape::implicit_gradient(const glm::dvec3& x) const {
  if (fold.amplitude == 0.0) return ellipsoid.implicit_gradient(x);
  const glm::dvec3 l = unit_frame(ellipsoid, x);
  const double e = glm::length(l);
  if (e == 0.0) return {0, 0, 0};
  const glm::dvec3 u = l / e;
  glm::dvec3 gw;
  const double w = fold_w(fold, u, &gw);
  const double a = fold.amplitude;
  // F = e (1 + a w(u)) and du/dl = (I - u u^T) / e, so
  //   dF/dl = u (1 + a w) + a (grad w - u (u . grad w)),
  // and with l = diag(1/r) A^T (x - c), dF/dx = A diag(1/r) dF/dl.
  const glm::dvec3 g_l = u * (1.0 + a * w) + a * (gw - u * glm::dot(u, gw));
  return ellipsoid.axes * (g_l / ellipsoid.radii);
}

void Shape::crossings(const glm::dvec3& o, const glm::dvec3& d, std::vector<double>& out) const {
  double t0 = 0.0, t1 = 0.0;
  if (fold.amplitude == 0.0) {
    if (ellipsoid.intersect(o, d, t0, t1)) {
      out.push_back(t0);
      out.push_back(t1);
    }
    return;
  }
  const double a = fold.amplitude;
  // F >= e (1 - a), so the shape lies inside the ellipsoid scaled by 1 / (1 - a).
  Ellipsoid bound = ellipsoid;
  bound.radii /= 1.0 - a;
  if (!bound.intersect(o, d, t0, t1)) return;
  // Sphere tracing: |dF/dl| <= 1 + a + a |grad w| with |grad w| <= k pi sqrt(3), and
  // |dl/dt| <= |d| / min r, so F moves at most L per unit t and cannot reach 1 within
  // |F - 1| / L of a point. No crossing is stepped over; each found is bisected.
  const double rmin = std::min({ellipsoid.radii.x, ellipsoid.radii.y, ellipsoid.radii.z});
  const double lipschitz =
      (1.0 + a + a * fold.frequency * kPi * std::sqrt(3.0)) / rmin * glm::length(d);
  const double min_step = 1e-7 * (t1 - t0);
  double t = t0;
  double f = implicit(o + t * d) - 1.0;
  while (t < t1) {
    const double tn = std::min(t1, t + std::max(std::abs(f) / lipschitz, min_step));
    const double fn = implicit(o + tn * d) - 1.0;
    if ((f < 0.0) != (fn < 0.0)) {
      double lo = t, hi = tn, flo = f;
      for (int i = 0; i < 64 && hi - lo > 1e-12 * (1.0 + std::abs(hi)); ++i) {
        const double mid = 0.5 * (lo + hi);
        const double fm = implicit(o + mid * d) - 1.0;
        if ((fm < 0.0) == (flo < 0.0)) {
          lo = mid;
          flo = fm;
        } else {
          hi = mid;
        }
      }
      out.push_back(0.5 * (lo + hi));
    }
    t = tn;
    f = fn;
  }
}

glm::dvec3 Shape::half_extent() const {
  const double grow = fold.amplitude == 0.0 ? 1.0 : 1.0 / (1.0 - fold.amplitude);
  glm::dvec3 half(0.0);
  for (int a = 0; a < 3; ++a) {
    for (int c = 0; c < 3; ++c) half[a] += std::abs(ellipsoid.axes[c][a]) * ellipsoid.radii[c];
  }
  return half * grow;
}

namespace {

Shape shape(const char* name, std::uint16_t label, glm::dvec3 c, glm::dvec3 r, float intensity) {
  Shape s;
  s.substance = name;
  s.label = label;
  s.ellipsoid.centre = c;
  s.ellipsoid.radii = r;
  s.intensity = intensity;
  return s;
}

struct Look {
  const char* name;
  glm::vec3 colour;
};

// One substance per look, labels 1, 2, ... in order; every other property is Substance's
// default.
template <std::size_t N>
std::vector<Substance> substances_of(const Look (&looks)[N]) {
  std::vector<Substance> out;
  for (const Look& look : looks) {
    Substance s;
    s.name = look.name;
    s.label = static_cast<std::uint16_t>(out.size() + 1);
    s.colour = look.colour;
    out.push_back(s);
  }
  return out;
}

// Colours of the default substances, by label; every other property is Substance's default.
constexpr Look kLooks[] = {
    {"skin", {0.92f, 0.74f, 0.62f}},        {"skull", {0.95f, 0.93f, 0.85f}},
    {"csf", {0.55f, 0.70f, 0.92f}},         {"brain_left", {0.95f, 0.76f, 0.72f}},
    {"brain_right", {0.93f, 0.72f, 0.70f}}, {"ventricles", {0.30f, 0.50f, 0.90f}},
    {"eyes", {0.96f, 0.96f, 0.96f}},        {"lesion", {0.90f, 0.20f, 0.20f}},
};

}  // namespace

Phantom Phantom::head() {
  // LPS millimetres: +x patient left, +y posterior, +z superior; the face looks toward -y.
  // Painter's order: each shape overwrites those before it.
  Phantom p;
  p.shapes_ = {
      shape("skin", 1, {0, 0, 0}, {80, 100, 95}, 520.0f),
      shape("skull", 2, {0, 5, 12}, {70, 88, 80}, 140.0f),
      shape("csf", 3, {0, 5, 12}, {64, 82, 74}, 220.0f),
      shape("brain_left", 4, {31, 5, 15}, {30, 74, 62}, 660.0f),
      shape("brain_right", 5, {-31, 5, 15}, {30, 74, 62}, 640.0f),
      shape("ventricles", 6, {10, 5, 20}, {6, 25, 10}, 260.0f),
      shape("ventricles", 6, {-10, 5, 20}, {6, 25, 10}, 260.0f),
      shape("eyes", 7, {32, -74, -8}, {12, 12, 12}, 320.0f),
      shape("eyes", 7, {-32, -74, -8}, {12, 12, 12}, 320.0f),
      shape("lesion", 8, {-30, -20, 40}, {10, 10, 10}, 900.0f),
  };
  p.substances_ = substances_of(kLooks);
  return p;
}

Phantom Phantom::scaled(double factor) const {
  if (!(factor > 0.0) || !std::isfinite(factor)) throw Error("phantom: scale must be positive");
  Phantom p = *this;
  for (auto& s : p.shapes_) {
    s.ellipsoid.centre *= factor;
    s.ellipsoid.radii *= factor;
  }
  return p;
}

Phantom Phantom::fitted(const std::int64_t dims[3], const glm::dvec3& spacing, double fill) const {
  glm::dvec3 half(0.0);
  for (const auto& s : shapes_)
    half = glm::max(half, glm::abs(s.ellipsoid.centre) + s.half_extent());
  double factor = std::numeric_limits<double>::max();
  for (int a = 0; a < 3; ++a) {
    if (dims[a] <= 0 || !(spacing[a] > 0.0)) throw Error("phantom: grid must be positive");
    factor = std::min(factor, fill * 0.5 * static_cast<double>(dims[a]) * spacing[a] / half[a]);
  }
  return scaled(factor);
}

Phantom Phantom::head_for_grid(const std::int64_t dims[3], const glm::dvec3& spacing, double fill) {
  return head().fitted(dims, spacing, fill);
}

Phantom Phantom::cortex() {
  // A sphere of radius 64 mm folded by w with k = 5 (a period of 0.4 of the unit diameter,
  // about 26 mm of arc: gyri and sulci about 12 mm wide) and a = 0.1 (radius 58-71 mm, so
  // sulci up to 13 mm deep; walls up to a k pi = 57 degrees from the sphere). The white core
  // is the same folded sphere scaled by 1 - 3/64: the ribbon is 2.7-3.3 mm along the radius.
  // T1-like intensities: white matter brighter than grey, background dark.
  constexpr double kRadius = 64.0, kRibbon = 3.0;
  const Fold fold{0.1, 5.0};
  Phantom p;
  Shape grey = shape("grey_matter", 1, {0, 0, 0}, glm::dvec3(kRadius), 550.0f);
  grey.fold = fold;
  Shape white = shape("white_matter", 2, {0, 0, 0}, glm::dvec3(kRadius - kRibbon), 800.0f);
  white.fold = fold;
  p.shapes_ = {grey, white};
  static constexpr Look kCortexLooks[] = {{"grey_matter", {0.85f, 0.62f, 0.58f}},
                                          {"white_matter", {0.96f, 0.93f, 0.86f}}};
  p.substances_ = substances_of(kCortexLooks);
  return p;
}

Phantom Phantom::cortex_for_grid(const std::int64_t dims[3], const glm::dvec3& spacing,
                                 double fill) {
  return cortex().fitted(dims, spacing, fill);
}

std::uint16_t Phantom::label_at(const glm::dvec3& x) const {
  std::uint16_t label = 0;
  for (const auto& s : shapes_) {
    if (s.implicit(x) <= 1.0) label = s.label;
  }
  return label;
}

float Phantom::intensity_at(const glm::dvec3& x) const {
  float value = 0.0f;
  for (const auto& s : shapes_) {
    if (s.implicit(x) <= 1.0) value = s.intensity;
  }
  return value;
}

Volume Phantom::rasterise(const std::int64_t dims[3], const glm::dvec3& spacing,
                          const RasterOptions& options) const {
  Volume v;
  for (int a = 0; a < 3; ++a) v.dims[a] = dims[a];
  v.spacing = spacing;
  v.origin = -0.5 *
             glm::dvec3(static_cast<double>(dims[0] - 1), static_cast<double>(dims[1] - 1),
                        static_cast<double>(dims[2] - 1)) *
             spacing;
  for (int a = 0; a < 3; ++a) {
    if (dims[a] <= 0 || dims[a] > 65535) throw Error("phantom: dims must be 1..65535");
    if (!(spacing[a] > 0.0) || !std::isfinite(spacing[a])) throw Error("phantom: bad spacing");
  }
  // The readers' bound (bsr_io's kMaxVoxels, 2^31): 2000^3 voxels would take 48 GB here.
  constexpr std::int64_t kMaxVoxels = std::int64_t{1} << 31;
  if (v.voxel_count() > kMaxVoxels) {
    throw Error("phantom: " + std::to_string(v.voxel_count()) + " voxels is over the limit of " +
                std::to_string(kMaxVoxels));
  }
  if (!(options.noise_fraction >= 0.0 && options.noise_fraction <= 1.0)) {
    throw Error("phantom: noise must be a fraction of the intensity range, 0..1");
  }
  const auto n = static_cast<std::size_t>(v.voxel_count());
  v.labels.assign(n, 0);
  if (options.with_intensity) {
    v.intensity.assign(n, 0.0f);
    v.intensity_type = ScalarType::Float32;
  }
  float imin = 0.0f, imax = 0.0f;
  for (const auto& s : shapes_) {
    imin = std::min(imin, s.intensity);
    imax = std::max(imax, s.intensity);
  }
  const double sigma = options.noise_fraction * (imax - imin);
  // Per shape a box outside which it cannot touch a voxel (one voxel of margin for the
  // partial-volume ramp).
  struct Box {
    glm::dvec3 lo, hi;
  };
  std::vector<Box> boxes;
  for (const auto& s : shapes_) {
    const glm::dvec3 half = s.half_extent();
    boxes.push_back({s.ellipsoid.centre - half - spacing, s.ellipsoid.centre + half + spacing});
  }
  const int threads = options.threads > 0 ? options.threads : std::max(1, omp_get_max_threads());
  const std::int64_t nx = dims[0], ny = dims[1], nz = dims[2];
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (std::int64_t z = 0; z < nz; ++z) {
    // One generator per slice: the noise does not depend on the thread count.
    std::mt19937_64 rng(options.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(z));
    std::normal_distribution<double> noise(0.0, sigma > 0.0 ? sigma : 1.0);
    for (std::int64_t y = 0; y < ny; ++y) {
      for (std::int64_t x = 0; x < nx; ++x) {
        const glm::dvec3 p = v.origin + glm::dvec3(x, y, z) * spacing;
        std::uint16_t label = 0;
        double value = 0.0;
        for (std::size_t k = 0; k < shapes_.size(); ++k) {
          const Box& b = boxes[k];
          if (p.x < b.lo.x || p.y < b.lo.y || p.z < b.lo.z || p.x > b.hi.x || p.y > b.hi.y ||
              p.z > b.hi.z) {
            continue;
          }
          const Shape& e = shapes_[k];
          const double f = e.implicit(p);
          if (f <= 1.0) label = shapes_[k].label;
          double m = f <= 1.0 ? 1.0 : 0.0;
          if (options.partial_volume) {
            // Signed distance to first order, (f - 1) / |grad f|, and the voxel box's width
            // along the normal: the box's share inside a planar boundary is a linear ramp.
            const glm::dvec3 g = e.implicit_gradient(p);
            const double gl = glm::length(g);
            if (gl > 0.0) {
              const glm::dvec3 nrm = g / gl;
              const double width = std::abs(nrm.x) * spacing.x + std::abs(nrm.y) * spacing.y +
                                   std::abs(nrm.z) * spacing.z;
              m = std::clamp(0.5 - ((f - 1.0) / gl) / width, 0.0, 1.0);
            }
          }
          value += m * (shapes_[k].intensity - value);
        }
        const auto idx = static_cast<std::size_t>(x + nx * (y + ny * z));
        v.labels[idx] = label;
        if (options.with_intensity) {
          if (sigma > 0.0) value += noise(rng);
          v.intensity[idx] = static_cast<float>(value);
        }
      }
    }
  }
  return v;
}

Truth Phantom::trace(const Volume& grid, const std::vector<Substance>& substances, const View& view,
                     const Light& light, const std::optional<ClipPolygon>& clip,
                     const glm::vec3& background) const {
  view.validate();
  Truth t;
  t.width = view.width;
  t.height = view.height;
  const std::size_t npx = static_cast<std::size_t>(view.width) * view.height;
  t.substance.assign(npx, -1);
  t.depth_mm.assign(npx, std::numeric_limits<float>::infinity());
  t.normal.assign(npx, glm::vec3(0.0f));
  t.colour.assign(npx, glm::dvec3(background));
  t.opacity.assign(npx, 0.0);
  t.in_clip.assign(npx, 0);
  t.clip_point.assign(npx, glm::dvec3(0.0));
  t.clip_intensity.assign(npx, std::numeric_limits<double>::quiet_NaN());

  std::vector<int> label_to_sub(65536, -1);
  for (std::size_t i = 0; i < substances.size(); ++i)
    label_to_sub[substances[i].label] = static_cast<int>(i);
  double imin = 0.0, imax = 1.0;
  if (grid.has_intensity()) {
    const auto [lo, hi] = std::minmax_element(grid.intensity.begin(), grid.intensity.end());
    imin = *lo;
    imax = *hi;
  }
  const glm::dvec3 centre = grid.center_world();
  const glm::dmat3 rt = glm::transpose(view.rotation);
  const glm::dvec3 dir = view.forward();
  const double front = -grid.bounding_radius_mm();
  const glm::dvec2 cv = glm::dvec2(0.5 * view.width, 0.5 * view.height) + view.pan_px;

  // The clip polygon's plane (Newell) and winding.
  bool clip_ok = false;
  glm::dvec3 pn(0.0);
  if (clip && clip->vertices.size() >= 3) {
    const auto& vs = clip->vertices;
    for (std::size_t i = 0; i < vs.size(); ++i) pn += glm::cross(vs[i], vs[(i + 1) % vs.size()]);
    const double len = glm::length(pn);
    if (len > 0.0) {
      pn /= len;
      clip_ok = std::abs(glm::dot(pn, dir)) > 1e-9;
    }
  }

#pragma omp parallel for schedule(dynamic, 4)
  for (int py = 0; py < view.height; ++py) {
    std::vector<std::pair<double, int>> events;
    std::vector<double> crossing_t;
    std::vector<double> entry_t(substances.size());
    std::vector<int> entry_shape(substances.size());
    struct Layer {
      double t;
      int sub;
      int shape;
    };
    std::vector<Layer> layers;
    for (int px = 0; px < view.width; ++px) {
      const std::size_t p = static_cast<std::size_t>(py) * view.width + px;
      const glm::dvec3 o = centre + rt * glm::dvec3((px + 0.5 - cv.x) * view.pixel_mm,
                                                    (py + 0.5 - cv.y) * view.pixel_mm, 0.0);
      events.clear();
      for (std::size_t k = 0; k < shapes_.size(); ++k) {
        crossing_t.clear();
        shapes_[k].crossings(o, dir, crossing_t);
        for (double tk : crossing_t) events.emplace_back(tk, static_cast<int>(k));
      }
      std::sort(events.begin(), events.end());
      std::fill(entry_t.begin(), entry_t.end(), std::numeric_limits<double>::infinity());
      for (std::size_t e = 0; e + 1 < events.size(); ++e) {
        const double ta = events[e].first, tb = events[e + 1].first;
        if (tb - ta < 1e-9) continue;
        const int s = label_to_sub[label_at(o + 0.5 * (ta + tb) * dir)];
        if (s >= 0 &&
            entry_t[static_cast<std::size_t>(s)] == std::numeric_limits<double>::infinity()) {
          entry_t[static_cast<std::size_t>(s)] = ta;
          entry_shape[static_cast<std::size_t>(s)] = events[e].second;
        }
      }
      layers.clear();
      for (std::size_t s = 0; s < substances.size(); ++s) {
        if (!substances[s].visible || substances[s].opacity <= 0.0f) continue;
        if (std::isfinite(entry_t[s]))
          layers.push_back({entry_t[s], static_cast<int>(s), entry_shape[s]});
      }
      std::sort(layers.begin(), layers.end(), [](const Layer& a, const Layer& b) {
        return a.t < b.t || (a.t == b.t && a.sub < b.sub);
      });

      bool in_clip = false;
      double tc = 0.0;
      glm::dvec3 xc(0.0);
      if (clip_ok) {
        tc = glm::dot(clip->vertices[0] - o, pn) / glm::dot(dir, pn);
        xc = o + tc * dir;
        in_clip = true;
        const auto& vs = clip->vertices;
        for (std::size_t i = 0; i < vs.size() && in_clip; ++i) {
          const glm::dvec3 e = vs[(i + 1) % vs.size()] - vs[i];
          in_clip = glm::dot(glm::cross(e, xc - vs[i]), pn) >= 0.0;
        }
      }
      t.in_clip[p] = in_clip ? 1 : 0;
      if (in_clip) {
        t.clip_point[p] = xc;
        t.clip_intensity[p] = imax > imin ? (intensity_at(xc) - imin) / (imax - imin) : 0.5;
      }

      glm::dvec3 c(0.0);
      double op = 0.0;
      bool have_front = false;
      bool clip_done = !in_clip;
      auto paint = [&]() {
        clip_done = true;
        const int s = label_to_sub[label_at(xc)];
        if (s < 0) return;
        const Substance& cs = substances[static_cast<std::size_t>(s)];
        if (!cs.visible || !cs.permeable || cs.opacity <= 0.0f) return;
        glm::dvec3 col;
        if (clip->paint == ClipPaint::Colour) {
          col = glm::dvec3(clip->colour);
        } else if (grid.has_intensity()) {
          col = glm::dvec3(
              apply_window(static_cast<float>(t.clip_intensity[p]), cs.center, cs.window));
        } else {
          col = glm::dvec3(cs.colour);
        }
        const double a = cs.opacity * (1.0 - op);
        c += a * col;
        op += a;
        if (!have_front) {
          have_front = true;
          t.substance[p] = s;
          t.depth_mm[p] = static_cast<float>(tc);
          t.normal[p] = glm::vec3(glm::dot(pn, dir) > 0.0 ? -pn : pn);
        }
      };
      for (const Layer& l : layers) {
        if (!clip_done && l.t >= tc) paint();
        const Substance& s = substances[static_cast<std::size_t>(l.sub)];
        if (in_clip && l.t < tc && s.permeable) continue;
        glm::dvec3 n = shapes_[static_cast<std::size_t>(l.shape)].implicit_gradient(o + l.t * dir);
        n = glm::normalize(n);
        if (glm::dot(n, dir) > 0.0) n = -n;
        const double f = reference_eq8(s, light, -glm::dot(n, dir), l.t - front);
        const double a = s.opacity * (1.0 - op);
        c += a * f * glm::dvec3(s.colour);
        op += a;
        if (!have_front) {
          have_front = true;
          t.substance[p] = l.sub;
          t.depth_mm[p] = static_cast<float>(l.t);
          t.normal[p] = glm::vec3(n);
        }
      }
      if (!clip_done) paint();
      t.colour[p] = c + (1.0 - op) * glm::dvec3(background);
      t.opacity[p] = op;
    }
  }
  return t;
}

double reference_eq8(const Substance& s, const Light& light, double cos_theta,
                     double depth_from_front_mm) {
  const double theta = std::acos(std::clamp(cos_theta, 0.0, 1.0));  // G toward the viewer
  const double cos_mu = std::cos(2.0 * theta);                      // eq. 7
  const double specular =
      cos_mu > 0.0 ? std::pow(cos_mu, static_cast<double>(s.specular_exponent)) : 0.0;
  double incident = static_cast<double>(light.intensity);  // I_i / (K + q.k), times K
  if (light.attenuation) {
    incident *=
        light.attenuation_k_mm / (light.attenuation_k_mm + std::max(0.0, depth_from_front_mm));
  }
  return static_cast<double>(s.ambient) +
         incident * (static_cast<double>(s.diffuse) * std::cos(theta) +
                     static_cast<double>(s.specular) * specular);
}

namespace {

Scene make_scene(Phantom phantom, const std::int64_t dims[3], const glm::dvec3& spacing,
                 const RasterOptions& options) {
  Scene scene;
  scene.phantom = std::move(phantom);
  scene.volume = std::make_shared<const Volume>(scene.phantom.rasterise(dims, spacing, options));
  scene.substances = scene.phantom.substances();
  return scene;
}

}  // namespace

Scene make_head_scene(const std::int64_t dims[3], const glm::dvec3& spacing,
                      const RasterOptions& options) {
  return make_scene(Phantom::head_for_grid(dims, spacing), dims, spacing, options);
}

Scene make_cortex_scene(const std::int64_t dims[3], const glm::dvec3& spacing,
                        const RasterOptions& options) {
  return make_scene(Phantom::cortex_for_grid(dims, spacing), dims, spacing, options);
}

}  // namespace bsr::phantom
