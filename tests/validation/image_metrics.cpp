#include "validation/image_metrics.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "bsr/error.hpp"

namespace bsr::validation {

namespace {

void same_size(const Frame& a, const Frame& b) {
  if (a.width != b.width || a.height != b.height) {
    throw Error("image metrics: frames of " + std::to_string(a.width) + "x" +
                std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                std::to_string(b.height));
  }
}

cv::Mat luma(const Frame& f) {
  cv::Mat out(f.height, f.width, CV_64F);
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const std::uint8_t* p = &f.rgba[4 * (static_cast<std::size_t>(y) * f.width + x)];
      out.at<double>(y, x) = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
    }
  }
  return out;
}

}  // namespace

double ssim(const Frame& a, const Frame& b) {
  same_size(a, b);
  const cv::Mat x = luma(a), y = luma(b);
  const double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  const cv::Size window(11, 11);
  const double sigma = 1.5;
  cv::Mat mx, my, xx, yy, xy;
  cv::GaussianBlur(x, mx, window, sigma);
  cv::GaussianBlur(y, my, window, sigma);
  cv::GaussianBlur(x.mul(x), xx, window, sigma);
  cv::GaussianBlur(y.mul(y), yy, window, sigma);
  cv::GaussianBlur(x.mul(y), xy, window, sigma);
  const cv::Mat mx2 = mx.mul(mx), my2 = my.mul(my), mxy = mx.mul(my);
  const cv::Mat sx = xx - mx2, sy = yy - my2, sxy = xy - mxy;
  const cv::Mat num = (2 * mxy + c1).mul(2 * sxy + c2);
  const cv::Mat den = (mx2 + my2 + c1).mul(sx + sy + c2);
  cv::Mat map;
  cv::divide(num, den, map);
  return cv::mean(map)[0];
}

double rmse(const Frame& a, const Frame& b) {
  same_size(a, b);
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const double d =
          static_cast<double>(a.rgba[4 * i + c]) - static_cast<double>(b.rgba[4 * i + c]);
      sum += d * d;
    }
  }
  return std::sqrt(sum / (3.0 * static_cast<double>(a.pixel_count())));
}

double psnr(const Frame& a, const Frame& b) {
  const double e = rmse(a, b);
  return e > 0.0 ? 20.0 * std::log10(255.0 / e) : std::numeric_limits<double>::infinity();
}

}  // namespace bsr::validation
