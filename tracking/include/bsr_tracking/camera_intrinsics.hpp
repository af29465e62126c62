#pragma once
#include <string>
#include <vector>

namespace bsr::tracking {

// A pinhole camera with OpenCV's distortion model, as OpenCV's calibration tools write it.
struct CameraIntrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // pixels
  std::vector<double> distortion;                 // k1 k2 p1 p2 [k3 ...], may be empty
  int width = 0, height = 0;                      // 0 when the file does not say

  // Throws bsr::Error naming `what` for a focal length that is not positive and finite, a
  // principal point or distortion coefficient that is not finite, or a distortion vector whose
  // length OpenCV does not accept (0, 4, 5, 8, 12 or 14).
  void validate(const std::string& what) const;
};

// Reads an OpenCV YAML or XML file with `camera_matrix` (3x3) and `distortion_coefficients`
// (and, if present, `image_width` / `image_height`), the names OpenCV's calibration sample
// writes. Throws bsr::Error naming the file and what is missing or wrong.
CameraIntrinsics read_camera_intrinsics(const std::string& path);

}  // namespace bsr::tracking
