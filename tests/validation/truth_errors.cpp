#include "truth_errors.hpp"

#include <algorithm>
#include <cmath>

#include "bsr/shading.hpp"
#include "statistics.hpp"
#include "validation/image_metrics.hpp"

namespace bsr::validation {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = Errors::kNaN;
}  // namespace

// Pixels at least one voxel inside the true silhouette.
std::vector<std::uint8_t> interior(const phantom::Truth& t, int r) {
  std::vector<std::uint8_t> in(t.substance.size(), 0);
  for (int y = r; y < t.height - r; ++y) {
    for (int x = r; x < t.width - r; ++x) {
      bool all = true;
      for (int dy = -r; dy <= r && all; ++dy) {
        for (int dx = -r; dx <= r && all; ++dx) {
          all = t.substance[static_cast<std::size_t>(y + dy) * static_cast<std::size_t>(t.width) +
                            static_cast<std::size_t>(x + dx)] >= 0;
        }
      }
      in[static_cast<std::size_t>(y) * static_cast<std::size_t>(t.width) +
         static_cast<std::size_t>(x)] = all ? 1 : 0;
    }
  }
  return in;
}

Frame truth_image(const phantom::Truth& t) {
  Frame f;
  f.width = t.width;
  f.height = t.height;
  f.rgba.assign(f.pixel_count() * 4, 255);
  for (std::size_t i = 0; i < f.pixel_count(); ++i) {
    for (int c = 0; c < 3; ++c) {
      f.rgba[4 * i + c] =
          static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(t.colour[i][c], 0.0, 1.0)));
    }
  }
  return f;
}

Frame difference_image(const Frame& a, const Frame& b) {
  Frame d = a;
  for (std::size_t i = 0; i < a.pixel_count(); ++i) {
    for (int c = 0; c < 3; ++c) {
      // Four times the difference, so a few levels show.
      d.rgba[4 * i + c] = static_cast<std::uint8_t>(
          std::min(255, 4 * std::abs(int{a.rgba[4 * i + c]} - int{b.rgba[4 * i + c]})));
    }
  }
  return d;
}

Errors against_truth(const Frame& shaded, const Frame& ids, bool has_depth_normals,
                     const phantom::Phantom& ph, const phantom::Truth& t, const phantom::Truth& tc,
                     const Frame& cut_frame, const Volume& v, const std::vector<Substance>& subs) {
  Errors e;
  const int margin = static_cast<int>(std::ceil(std::max({v.spacing.x, v.spacing.y, v.spacing.z}) /
                                                (2.0 * v.bounding_radius_mm() / t.width)));
  const auto in = interior(t, std::max(1, margin));
  std::size_t silhouette = 0, mismatch = 0, holes = 0;
  std::vector<double> depth, normal;
  for (std::size_t i = 0; i < ids.pixel_count(); ++i) {
    const std::int32_t a = ids.substance[i], b = t.substance[i];
    if (a >= 0 || b >= 0) {
      ++silhouette;
      mismatch += a != b ? 1 : 0;
    }
    if (in[i] && a < 0) ++holes;
    // A method that gives no depth (+inf) or no normal (none, or zero) there is not
    // counted: its figure is NaN when it gives none anywhere.
    if (has_depth_normals && in[i] && a == b && a >= 0) {
      if (std::isfinite(shaded.depth_mm[i])) {
        depth.push_back(std::abs(static_cast<double>(shaded.depth_mm[i] - t.depth_mm[i])));
      }
      if (!shaded.normal.empty() && glm::length(shaded.normal[i]) > 0.0f) {
        const double c = std::clamp(static_cast<double>(glm::dot(glm::normalize(shaded.normal[i]),
                                                                 glm::normalize(t.normal[i]))),
                                    -1.0, 1.0);
        normal.push_back(std::acos(c) * 180.0 / kPi);
      }
    }
  }
  e.id_mismatch =
      silhouette ? static_cast<double>(mismatch) / static_cast<double>(silhouette) : 0.0;
  e.hole_px = static_cast<double>(holes);
  if (has_depth_normals) {
    e.depth_mean = mean(depth);
    e.depth_p95 = percentile(depth, 0.95);
    e.normal_mean = mean(normal);
    e.normal_p95 = percentile(normal, 0.95);
  }
  const Frame truth = truth_image(t);
  e.rmse = rmse(shaded, truth);
  e.psnr = psnr(shaded, truth);
  e.ssim = ssim(shaded, truth);
  // The cut: each pixel whose ray meets the clip plane inside a permeable substance, against
  // the analytic intensity there through that substance's center/window, as BSR paints it
  // (the phantom's substances are opaque, so the cut is that grey alone). Measured on the quick
  // phantom: the median pixel is within 0.33 of a level; the RMSE comes from the pixels at
  // substance boundaries, where a voxel's partial-volume intensity meets a step in the truth.
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < cut_frame.pixel_count(); ++i) {
    if (!tc.in_clip[i] || !std::isfinite(tc.clip_intensity[i])) continue;
    const std::uint16_t label = ph.label_at(tc.clip_point[i]);
    const auto it = std::find_if(subs.begin(), subs.end(),
                                 [&](const Substance& x) { return x.label == label; });
    if (label == 0 || it == subs.end()) continue;
    const Substance& s = *it;
    if (!s.permeable || !s.visible || s.opacity < 1.0f) continue;
    const double expected =
        255.0 * apply_window(static_cast<float>(tc.clip_intensity[i]), s.center, s.window);
    const double grey = (static_cast<double>(cut_frame.rgba[4 * i]) +
                         static_cast<double>(cut_frame.rgba[4 * i + 1]) +
                         static_cast<double>(cut_frame.rgba[4 * i + 2])) /
                        3.0;
    sum += (grey - expected) * (grey - expected);
    ++n;
  }
  e.cut_rmse = n ? std::sqrt(sum / static_cast<double>(n)) : kNaN;
  return e;
}

// Agreement with the reference method's frames, for data with no truth.
Errors against_reference(const Frame& shaded, const Frame& ids, const Frame& ref_shaded,
                         const Frame& ref_ids) {
  Errors e;
  std::size_t silhouette = 0, mismatch = 0;
  for (std::size_t i = 0; i < ids.pixel_count(); ++i) {
    const std::int32_t a = ids.substance[i], b = ref_ids.substance[i];
    if (a >= 0 || b >= 0) {
      ++silhouette;
      mismatch += a != b ? 1 : 0;
    }
  }
  e.id_mismatch =
      silhouette ? static_cast<double>(mismatch) / static_cast<double>(silhouette) : 0.0;
  e.rmse = rmse(shaded, ref_shaded);
  e.psnr = psnr(shaded, ref_shaded);
  e.ssim = ssim(shaded, ref_shaded);
  return e;
}

}  // namespace bsr::validation
