#include "support/synthetic_camera.hpp"

#include <cmath>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

namespace bsr::test {

tracking::CameraIntrinsics camera() {
  tracking::CameraIntrinsics c;
  c.fx = c.fy = 800.0;
  c.cx = 319.5;
  c.cy = 239.5;
  c.width = kWidth;
  c.height = kHeight;
  return c;
}

Printed print_marker(int id, double length, int px) {
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  cv::Mat marker;
  cv::aruco::drawMarker(dictionary, id, px, marker, 1);
  const int margin = px / 4;
  Printed p;
  cv::copyMakeBorder(marker, p.picture, margin, margin, margin, margin, cv::BORDER_CONSTANT, 255);
  const double s = length / px;  // mm per pixel; pixel u spans [u - 0.5, u + 0.5]
  p.pixel_to_plane = cv::Matx33d(s, 0, -length / 2 + (0.5 - margin) * s, 0, -s,
                                 length / 2 - (0.5 - margin) * s, 0, 0, 1);
  return p;
}

Printed print_board(int nx, int ny, double length, double separation, int first_id, int px) {
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  const double s = length / px;
  const int gap = static_cast<int>(std::lround(separation / s));
  const int margin = px / 4;
  const int w = nx * px + (nx - 1) * gap + 2 * margin;
  const int h = ny * px + (ny - 1) * gap + 2 * margin;
  Printed p;
  p.picture = cv::Mat(h, w, CV_8U, cv::Scalar(255));
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      cv::Mat marker;
      cv::aruco::drawMarker(dictionary, first_id + y * nx + x, px, marker, 1);
      marker.copyTo(p.picture(cv::Rect(margin + x * (px + gap), margin + y * (px + gap), px, px)));
    }
  }
  p.pixel_to_plane = cv::Matx33d(s, 0, (0.5 - margin) * s, 0, s, (0.5 - margin) * s, 0, 0, 1);
  return p;
}

// A homography, since the target is planar.
// Drawn at 4x and averaged down, as a sensor integrates over its pixels (point-sampling a
// warp instead biases corners inward by about a tenth of a pixel).
cv::Mat photograph(const Printed& target, const glm::dmat3& r, const glm::dvec3& t,
                   double noise_sigma, cv::RNG& noise) {
  constexpr int kSuper = 4;
  const tracking::CameraIntrinsics c = camera();
  // Pixel centres at integers at both scales: x_super = kSuper * (x + 0.5) - 0.5.
  const cv::Matx33d k(kSuper * c.fx, 0, kSuper * (c.cx + 0.5) - 0.5, 0, kSuper * c.fy,
                      kSuper * (c.cy + 0.5) - 0.5, 0, 0, 1);
  const cv::Matx33d rt(r[0].x, r[1].x, t.x, r[0].y, r[1].y, t.y, r[0].z, r[1].z, t.z);
  const cv::Matx33d h = k * rt * target.pixel_to_plane;
  cv::Mat super, frame;
  cv::warpPerspective(target.picture, super, cv::Mat(h),
                      cv::Size(kSuper * kWidth, kSuper * kHeight), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(110));
  cv::resize(super, frame, cv::Size(kWidth, kHeight), 0, 0, cv::INTER_AREA);
  cv::Mat n(frame.size(), CV_32F);
  noise.fill(n, cv::RNG::NORMAL, 0.0, noise_sigma);
  cv::Mat f;
  frame.convertTo(f, CV_32F);
  f += n;
  f.convertTo(frame, CV_8U);  // saturating
  return frame;
}

}  // namespace bsr::test
