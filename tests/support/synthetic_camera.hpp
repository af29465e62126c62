#pragma once
// A camera without a camera, for tests: ArUco markers and boards printed by OpenCV and
// photographed by a pinhole at a known pose, with sensor noise.
#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "bsr_tracking/camera_intrinsics.hpp"

namespace bsr::test {

constexpr int kWidth = 640, kHeight = 480;

// 640 x 480, f = 800 px, principal point at the centre, no distortion.
tracking::CameraIntrinsics camera();

// A target as printed: its picture (white quiet zone included) and the map from the
// picture's pixel coordinates (centres at integers, as OpenCV counts) to the target's plane
// in mm, in the frame ArucoTracker reports poses in.
struct Printed {
  cv::Mat picture;
  cv::Matx33d pixel_to_plane;
};

// One DICT_4X4_50 marker of side `length` mm, centred, y up, `px` pixels a side.
Printed print_marker(int id, double length, int px = 240);

// A GridBoard as OpenCV 4.6 defines it: origin at the first marker's top-left corner, x right,
// y down the board, z into it; markers numbered from first_id row by row from the top.
Printed print_board(int nx, int ny, double length, double separation, int first_id, int px = 120);

// The camera's view of a printed target at pose (R, t) (target to camera, mm), grey, with
// Gaussian noise of noise_sigma grey levels drawn from `noise`.
cv::Mat photograph(const Printed& target, const glm::dmat3& r, const glm::dvec3& t,
                   double noise_sigma, cv::RNG& noise);

}  // namespace bsr::test
