#include "bsr_tracking/camera_intrinsics.hpp"

#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"

namespace bsr::tracking {

void CameraIntrinsics::validate(const std::string& what) const {
  if (!(std::isfinite(fx) && fx > 0.0 && std::isfinite(fy) && fy > 0.0)) {
    throw Error(what + ": the focal lengths must be positive and finite (fx " + std::to_string(fx) +
                ", fy " + std::to_string(fy) + ")");
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) {
    throw Error(what + ": the principal point is not finite");
  }
  const std::size_t n = distortion.size();
  if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
    throw Error(what + ": " + std::to_string(n) +
                " distortion coefficients (OpenCV takes 0, 4, 5, 8, 12 or 14)");
  }
  for (const double d : distortion) {
    if (!std::isfinite(d)) throw Error(what + ": a distortion coefficient is not finite");
  }
  if (width < 0 || height < 0) throw Error(what + ": a negative image size");
}

namespace {

// OpenCV logs a parse error as an "[ERROR...]" line before it throws; the user gets one line
// from us instead.
struct SilentOpenCv {
  cv::utils::logging::LogLevel before =
      cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  ~SilentOpenCv() { cv::utils::logging::setLogLevel(before); }
};

CameraIntrinsics read_intrinsics(const std::string& path) {
  // Read through the gate (a regular file, at most 16 MiB), then parsed from memory: OpenCV
  // never opens the name.
  const std::string text = io::read_text_file(path, "camera intrinsics", io::kMaxDocumentBytes);
  const SilentOpenCv quiet;
  cv::FileStorage fs;
  try {
    if (!fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY)) {
      throw Error(path + ": cannot read camera intrinsics (not an OpenCV YAML or XML file?)");
    }
  } catch (const cv::Exception& e) {
    throw Error(path + ": not an OpenCV YAML or XML file (" + io::quote(e.err, 120) + ")");
  }
  cv::Mat k, d;
  try {
    fs["camera_matrix"] >> k;
    fs["distortion_coefficients"] >> d;
  } catch (const cv::Exception& e) {
    throw Error(path + ": camera_matrix or distortion_coefficients unreadable (" +
                io::quote(e.err, 120) + ")");
  }
  if (k.empty()) throw Error(path + ": no camera_matrix");
  if (k.rows != 3 || k.cols != 3) throw Error(path + ": camera_matrix is not 3x3");
  k.convertTo(k, CV_64F);
  CameraIntrinsics c;
  c.fx = k.at<double>(0, 0);
  c.fy = k.at<double>(1, 1);
  c.cx = k.at<double>(0, 2);
  c.cy = k.at<double>(1, 2);
  if (k.at<double>(0, 1) != 0.0 || k.at<double>(1, 0) != 0.0 || k.at<double>(2, 0) != 0.0 ||
      k.at<double>(2, 1) != 0.0 || k.at<double>(2, 2) != 1.0) {
    throw Error(path + ": camera_matrix is not of the form [fx 0 cx; 0 fy cy; 0 0 1]");
  }
  if (!d.empty()) {
    d.convertTo(d, CV_64F);
    d = d.reshape(1, 1);
    c.distortion.assign(d.ptr<double>(0), d.ptr<double>(0) + d.cols);
  }
  if (!fs["image_width"].empty()) c.width = static_cast<int>(fs["image_width"]);
  if (!fs["image_height"].empty()) c.height = static_cast<int>(fs["image_height"]);
  c.validate(path);
  return c;
}

}  // namespace

CameraIntrinsics read_camera_intrinsics(const std::string& path) {
  return io::guard_file(path, [&] { return read_intrinsics(path); });
}

}  // namespace bsr::tracking
