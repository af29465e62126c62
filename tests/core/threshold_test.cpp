// Intensity-only input: Otsu's threshold and the labels thresholds give.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "bsr/error.hpp"
#include "bsr/threshold.hpp"

namespace bsr {
namespace {

TEST(Threshold, OtsuSplitsTwoSeparatedClasses) {
  // Two Gaussian classes at 100 and 400 (sd 20): the optimal split lies between them, and
  // within a bin of the midpoint because the classes are equal in size and spread.
  std::mt19937 rng(7);
  std::normal_distribution<float> a(100.0f, 20.0f), b(400.0f, 20.0f);
  std::vector<float> v;
  for (int i = 0; i < 50000; ++i) {
    v.push_back(a(rng));
    v.push_back(b(rng));
  }
  v.push_back(NAN);  // ignored
  const double t = otsu_threshold(v.data(), v.size());
  const double bin =
      (*std::max_element(v.begin(), v.end() - 1) - *std::min_element(v.begin(), v.end() - 1)) /
      1024.0;
  EXPECT_NEAR(t, 250.0, 15.0 + bin);
  std::size_t below = 0;
  for (std::size_t i = 0; i + 1 < v.size(); ++i) below += v[i] < t ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(below) / 100000.0, 0.5, 0.001);
}

TEST(Threshold, OtsuRefusesAConstantOrEmptyImage) {
  const std::vector<float> flat(100, 3.0f);
  EXPECT_THROW(otsu_threshold(flat.data(), flat.size()), Error);
  const std::vector<float> none = {NAN, INFINITY};
  EXPECT_THROW(otsu_threshold(none.data(), none.size()), Error);
}

TEST(Threshold, LabelsCountTheThresholdsAtOrBelow) {
  const std::vector<float> v = {-5.0f, 0.0f, 9.99f, 10.0f, 10.01f, 20.0f, 1e9f, NAN};
  const std::vector<double> t = {0.0, 10.0, 20.0};
  std::vector<std::uint16_t> labels(v.size(), 99);
  threshold_labels(v.data(), v.size(), t.data(), t.size(), labels.data());
  EXPECT_EQ(labels, (std::vector<std::uint16_t>{0, 1, 1, 2, 2, 3, 3, 0}));
}

TEST(Threshold, BadThresholdsRefused) {
  const std::vector<float> v = {1.0f};
  std::uint16_t l = 0;
  const std::vector<double> descending = {5.0, 1.0};
  const std::vector<double> equal = {1.0, 1.0};
  const std::vector<double> nan = {NAN};
  EXPECT_THROW(threshold_labels(v.data(), 1, descending.data(), 2, &l), Error);
  EXPECT_THROW(threshold_labels(v.data(), 1, equal.data(), 2, &l), Error);
  EXPECT_THROW(threshold_labels(v.data(), 1, nan.data(), 1, &l), Error);
  EXPECT_THROW(threshold_labels(v.data(), 1, nullptr, 0, &l), Error);
}

}  // namespace
}  // namespace bsr
