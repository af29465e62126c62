#include "image_compare.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "bsr/error.hpp"
#include "bsr_vtk/frame_image.hpp"

namespace bsr::test {

namespace {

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
  if (a.width != b.width || a.height != b.height) {
    throw Error("ssim: frames of " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                " and " + std::to_string(b.width) + "x" + std::to_string(b.height));
  }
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
  cv::Mat num = (2 * mxy + c1).mul(2 * sxy + c2);
  cv::Mat den = (mx2 + my2 + c1).mul(sx + sy + c2);
  cv::Mat map;
  cv::divide(num, den, map);
  return cv::mean(map)[0];
}

BaselineResult compare_with_baseline(const Frame& frame, const std::string& name,
                                     const std::string& out_dir, double threshold) {
  namespace fs = std::filesystem;
  const fs::path baseline = fs::path(BSR_BASELINE_DIR) / (name + ".png");
  BaselineResult r;
  if (const char* u = std::getenv("BSR_UPDATE_BASELINES"); u && std::string(u) == "1") {
    vtk::write_png(frame, baseline.string());
    r.passed = true;
    r.ssim = 1.0;
    r.message = "wrote baseline " + baseline.string();
    return r;
  }
  const fs::path actual = fs::path(out_dir) / (name + ".actual.png");
  if (!fs::exists(baseline)) {
    vtk::write_png(frame, actual.string());
    r.message = "no baseline " + baseline.string() + "; this run's image is " + actual.string();
    return r;
  }
  const Frame expected = vtk::read_png(baseline.string());
  if (expected.width != frame.width || expected.height != frame.height) {
    vtk::write_png(frame, actual.string());
    r.message = "baseline " + baseline.string() + " has another size; this run's image is " +
                actual.string();
    return r;
  }
  r.ssim = ssim(frame, expected);
  r.passed = r.ssim >= threshold;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", r.ssim);
  r.message = name + ": SSIM " + buf + " against " + baseline.string();
  if (!r.passed) {
    vtk::write_png(frame, actual.string());
    r.message +=
        " (below " + std::to_string(threshold) + "); this run's image is " + actual.string();
  }
  return r;
}

}  // namespace bsr::test
