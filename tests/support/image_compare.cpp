#include "image_compare.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "bsr/error.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "validation/image_metrics.hpp"

namespace bsr::test {

double ssim(const Frame& a, const Frame& b) { return validation::ssim(a, b); }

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
