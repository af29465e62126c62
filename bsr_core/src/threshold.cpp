#include "bsr/threshold.hpp"

#include <omp.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bsr/error.hpp"

namespace bsr {

double otsu_threshold(const float* values, std::size_t count) {
  assert(values != nullptr || count == 0);
  float lo = std::numeric_limits<float>::infinity();
  float hi = -lo;
  for (std::size_t i = 0; i < count; ++i) {
    if (std::isfinite(values[i])) {
      lo = std::min(lo, values[i]);
      hi = std::max(hi, values[i]);
    }
  }
  if (!(lo <= hi)) throw Error("threshold: the intensities have no finite value");
  if (lo == hi) {
    throw Error("threshold: every intensity is " + std::to_string(lo) +
                "; no threshold separates a substance");
  }
  constexpr int kBins = 1024;
  std::vector<double> histogram(kBins, 0.0);
  const double scale = kBins / (double{hi} - lo);
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(values[i])) continue;
    const int b = std::min(kBins - 1, static_cast<int>((values[i] - double{lo}) * scale));
    histogram[b] += 1.0;
  }
  // Between-class variance w0 w1 (mu0 - mu1)^2 for a split after bin t, from running sums.
  double total = 0.0, total_moment = 0.0;
  for (int b = 0; b < kBins; ++b) {
    total += histogram[b];
    total_moment += b * histogram[b];
  }
  // Across an empty stretch of the histogram the variance is flat (no voxel changes class),
  // so the threshold is put in the middle of the widest-reaching run of maxima rather than
  // at its start, hugging the darker class.
  double w0 = 0.0, m0 = 0.0, best = -1.0;
  int first = 0, last = 0;
  for (int t = 0; t < kBins - 1; ++t) {
    w0 += histogram[t];
    m0 += t * histogram[t];
    const double w1 = total - w0;
    if (w0 == 0.0 || w1 == 0.0) continue;
    const double d = m0 / w0 - (total_moment - m0) / w1;
    const double between = w0 * w1 * d * d;
    if (between > best) {
      best = between;
      first = last = t;
    } else if (between == best && last == t - 1) {
      last = t;
    }
  }
  // A split after bin t is the upper edge of bin t.
  return lo + (0.5 * (first + last) + 1.0) / scale;
}

void threshold_labels(const float* values, std::size_t count, const double* thresholds,
                      std::size_t threshold_count, std::uint16_t* labels) {
  assert((values != nullptr && labels != nullptr) || count == 0);
  if (threshold_count == 0) throw Error("threshold: no thresholds given");
  if (threshold_count > 65535) throw Error("threshold: more than 65535 thresholds");
  for (std::size_t t = 0; t < threshold_count; ++t) {
    if (!std::isfinite(thresholds[t])) {
      throw Error("threshold: threshold " + std::to_string(thresholds[t]) + " is not finite");
    }
    if (t > 0 && !(thresholds[t] > thresholds[t - 1])) {
      throw Error("threshold: thresholds must ascend (" + std::to_string(thresholds[t - 1]) +
                  " then " + std::to_string(thresholds[t]) + ")");
    }
  }
  const auto n = static_cast<std::int64_t>(count);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    // NaN compares false with everything, so it stays background.
    const double v = values[i];
    labels[i] = static_cast<std::uint16_t>(
        std::upper_bound(thresholds, thresholds + threshold_count, v) - thresholds);
    if (std::isnan(v)) labels[i] = 0;
  }
}

}  // namespace bsr
