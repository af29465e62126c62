// How VTK's views are configured, measured on analytic label maps: a solid sphere (radius
// 40 mm) and a thin shell (40/36 mm), binary voxelisations at 1/1/1 and 1/1/5 mm, 8 views at
// 3.3 px/mm. Per setting: the silhouette's radius bias (px, from the area of an unlit render
// against the analytic 132 px), holes (background pixels the image border's background does
// not reach) and dark pixels (a lit render darker than ambient light alone).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "bsr/clip_polygon.hpp"
#include "bsr/substance.hpp"
#include "bsr/volume.hpp"
#include "bsr_vtk/vtk_view.hpp"

namespace bsr::test {
namespace {

constexpr double kPxPerMm = 3.3;
constexpr double kOuterMm = 40.0;
constexpr double kShellInnerMm = 36.0;
// The cap's area against the section's, and its centroid's distance from the section's.
constexpr double kCapAreaTolerance = 0.02;
constexpr double kCapCentroidPx = 1.0;

std::shared_ptr<const Volume> shell_volume(const glm::dvec3& spacing, double inner_mm) {
  auto v = std::make_shared<Volume>();
  for (int a = 0; a < 3; ++a) {
    v->dims[a] = static_cast<std::int64_t>(std::ceil((2.0 * kOuterMm + 12.0) / spacing[a]));
  }
  v->spacing = spacing;
  v->origin = -0.5 * glm::dvec3(v->dims[0] - 1, v->dims[1] - 1, v->dims[2] - 1) * spacing;
  v->labels.assign(static_cast<std::size_t>(v->voxel_count()), 0);
  std::size_t i = 0;
  for (std::int64_t z = 0; z < v->dims[2]; ++z) {
    for (std::int64_t y = 0; y < v->dims[1]; ++y) {
      for (std::int64_t x = 0; x < v->dims[0]; ++x, ++i) {
        const double r = glm::length(v->index_to_world(glm::dvec3(x, y, z)));
        v->labels[i] = r <= kOuterMm && r >= inner_mm ? 1 : 0;
      }
    }
  }
  return v;
}

struct Figures {
  double bias_px = 0.0;  // mean over the views
  long holes = 0, dark = 0;
};

Figures measure(const std::shared_ptr<const Volume>& volume, vtk::VtkViewOptions o) {
  Substance s;
  s.name = "shell";
  s.label = 1;
  s.colour = glm::vec3(0.9f);
  const int size = 300;
  const double pixel_mm = 1.0 / kPxPerMm;
  const double r_px = kOuterMm * kPxPerMm;
  const std::array<std::array<double, 2>, 8> views = {
      {{0, 0}, {37, 11}, {74, -23}, {111, 35}, {148, -8}, {185, 52}, {222, -41}, {259, 17}}};
  Figures f;
  for (const bool lit : {false, true}) {
    o.identity_colours = !lit;
    vtk::VtkView view(volume, {s}, o);
    for (const auto& [az, el] : views) {
      view.set_view(View::anterior(size, size, pixel_mm).orbited(az, el));
      const Frame fr = view.render_offscreen();
      long object = 0;
      std::vector<bool> background(fr.pixel_count());
      for (std::size_t p = 0; p < fr.pixel_count(); ++p) {
        const int m = std::max({fr.rgba[4 * p], fr.rgba[4 * p + 1], fr.rgba[4 * p + 2]});
        background[p] = m == 0;
        const int x = static_cast<int>(p % size), y = static_cast<int>(p / size);
        const double d = std::hypot(x + 0.5 - 0.5 * size, y + 0.5 - 0.5 * size);
        if (!lit) {
          object += m > 0 ? 1 : 0;
        } else if (d < r_px - 2.0 && m < 30) {
          ++f.dark;  // ambient alone on the substance is 0.15 x 0.9 x 255 = 34 levels
        }
      }
      // Holes: background that the border's background does not reach (4-connected).
      if (!lit) {
        std::vector<bool> seen(fr.pixel_count(), false);
        std::vector<std::size_t> stack;
        for (int k = 0; k < size; ++k) {
          for (const std::size_t p :
               {static_cast<std::size_t>(k), static_cast<std::size_t>((size - 1) * size + k),
                static_cast<std::size_t>(k * size),
                static_cast<std::size_t>(k * size + size - 1)}) {
            if (background[p] && !seen[p]) {
              seen[p] = true;
              stack.push_back(p);
            }
          }
        }
        while (!stack.empty()) {
          const std::size_t p = stack.back();
          stack.pop_back();
          const int x = static_cast<int>(p % size), y = static_cast<int>(p / size);
          for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
            if (x + dx < 0 || x + dx >= size || y + dy < 0 || y + dy >= size) continue;
            const std::size_t q = static_cast<std::size_t>((y + dy) * size + x + dx);
            if (background[q] && !seen[q]) {
              seen[q] = true;
              stack.push_back(q);
            }
          }
        }
        for (std::size_t p = 0; p < fr.pixel_count(); ++p) f.holes += background[p] && !seen[p];
      }
      if (!lit) f.bias_px += (std::sqrt(static_cast<double>(object) / M_PI) - r_px) / views.size();
    }
  }
  return f;
}

struct Setting {
  std::string name;
  vtk::VtkViewOptions options;
};

// The settings compared: each ray cast nearest at steps of 1, 1/2 (the default) and 1/4 of
// the smallest spacing and linear at 1/2; the surfaces unsmoothed (the default) and smoothed.
std::vector<Setting> settings() {
  std::vector<Setting> out;
  for (const auto m : {vtk::VtkMethod::RaycastCpu, vtk::VtkMethod::RaycastGpu}) {
    for (const auto& [name, step, linear] :
         {std::tuple<const char*, double, bool>{"nearest, step 1", 1.0, false},
          {"nearest, step 1/2", 0.5, false},
          {"nearest, step 1/4", 0.25, false},
          {"linear, step 1/2", 0.5, true}}) {
      vtk::VtkViewOptions o;
      o.method = m;
      o.sample_distance_voxels = step;
      o.linear_interpolation = linear;
      out.push_back({vtk::to_string(m) + std::string(" ") + name, o});
    }
  }
  for (const auto& [name, smooth] :
       {std::pair<const char*, int>{"surface", 0}, {"surface, smoothed 20", 20}}) {
    vtk::VtkViewOptions o;
    o.method = vtk::VtkMethod::Surface;
    o.smoothing_iterations = smooth;
    out.push_back({name, o});
  }
  return out;
}

// The table is the record (docs/ARCHITECTURE.md, "The VTK views' settings"); the checks are
// what the settings must keep true: no hole in a solid sphere in any view (every method
// measured 0), and linear sampling never larger than nearest where VTK interpolates (the GPU
// ray cast; before its transfer function's steps were closed, linear was 2.44 px too big
// against nearest's 1.21 at 1/1/1).
TEST(VtkSettings, Study) {
  for (const glm::dvec3 spacing : {glm::dvec3(1, 1, 1), glm::dvec3(1, 1, 5)}) {
    for (const double inner : {0.0, kShellInnerMm}) {
      const auto volume = shell_volume(spacing, inner);
      const std::string shape = inner > 0 ? "shell 40/36" : "sphere 40";
      std::printf("\n%s at %g/%g/%g mm\n", shape.c_str(), spacing.x, spacing.y, spacing.z);
      double gpu_nearest = 0.0;
      for (const Setting& s : settings()) {
        const Figures f = measure(volume, s.options);
        std::printf("  %-36s bias %+6.2f px  holes %5ld  dark %6ld\n", s.name.c_str(), f.bias_px,
                    f.holes, f.dark);
        if (inner == 0.0) {
          EXPECT_EQ(f.holes, 0) << s.name << ", " << shape;
        }
        if (s.options.method == vtk::VtkMethod::RaycastGpu) {
          if (!s.options.linear_interpolation && s.options.sample_distance_voxels == 0.5) {
            gpu_nearest = f.bias_px;
          }
          if (s.options.linear_interpolation) {
            EXPECT_LE(f.bias_px, gpu_nearest) << shape << " at z/x " << spacing.z;
          }
        }
      }
    }
  }
}

// The cut's cap in every view covers the plane's section of the object: a sphere cut through
// its centre by an oblique plane, seen from 30/20 degrees, its cap (flat, unlit, in the
// substance's own colour, which the lit volume or surfaces never hit exactly) against the
// analytic disc's projection, pi R^2 |n . d| (px^2).
TEST(VtkSettings, TheCapCoversTheSectionInEveryView) {
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.4, 1.0, 0.3));
  const glm::dvec3 e1 = glm::normalize(glm::cross(n, glm::dvec3(0, 0, 1)));
  const glm::dvec3 e2 = glm::cross(n, e1);
  const int size = 300;
  Substance sub;
  sub.name = "sphere";
  sub.label = 1;
  sub.colour = glm::vec3(0.2f, 0.8f, 0.4f);
  const std::uint8_t cap[3] = {51, 204, 102};
  for (const glm::dvec3 spacing : {glm::dvec3(1, 1, 1), glm::dvec3(1, 1, 5)}) {
    const auto volume = shell_volume(spacing, 0.0);
    const glm::dvec3 c(0.0);
    const ClipPolygon whole = [&] {
      ClipPolygon p = ClipPolygon::from_plane_widget(
          c - 60.0 * e1 - 60.0 * e2, c + 60.0 * e1 - 60.0 * e2, c - 60.0 * e1 + 60.0 * e2);
      p.extent = ClipExtent::WholePlane;
      return p;
    }();
    const View v = View::anterior(size, size, 1.0 / kPxPerMm).orbited(30, 20);
    const double disc =
        M_PI * std::pow(kOuterMm * kPxPerMm, 2) * std::abs(glm::dot(n, v.forward()));
    for (const auto m :
         {vtk::VtkMethod::RaycastCpu, vtk::VtkMethod::RaycastGpu, vtk::VtkMethod::Surface}) {
      vtk::VtkViewOptions o;
      o.method = m;
      vtk::VtkView view(volume, {sub}, o);
      view.set_view(v);
      view.set_clip(whole);
      const Frame f = view.render_offscreen();
      long count = 0;
      double cx = 0.0, cy = 0.0;
      for (std::size_t p = 0; p < f.pixel_count(); ++p) {
        if (f.rgba[4 * p] == cap[0] && f.rgba[4 * p + 1] == cap[1] && f.rgba[4 * p + 2] == cap[2]) {
          ++count;
          cx += static_cast<double>(p % size) + 0.5;
          cy += static_cast<double>(p / size) + 0.5;
        }
      }
      const double pixels = static_cast<double>(count);
      const double off =
          count ? std::hypot(cx / pixels - 0.5 * size, cy / pixels - 0.5 * size) : 0.0;
      std::printf(
          "%s at %g/%g/%g mm: cap %ld px, %.3f of the section's %.0f; centroid %.1f px "
          "off\n",
          vtk::to_string(m), spacing.x, spacing.y, spacing.z, count, pixels / disc, disc, off);
      // Measured 0.998-0.999 and 0.0 px in every view at both spacings (the GPU ray cast's
      // cap once covered 0.876 with its centroid 14 px off at 1/1/5, drawn in the view's own
      // renderer); two percent is the section's voxel staircase at most.
      EXPECT_NEAR(pixels / disc, 1.0, kCapAreaTolerance)
          << vtk::to_string(m) << " z/x " << spacing.z;
      EXPECT_LT(off, kCapCentroidPx) << vtk::to_string(m) << " z/x " << spacing.z;
    }
  }
}

}  // namespace
}  // namespace bsr::test
