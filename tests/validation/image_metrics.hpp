#pragma once
// Image metrics for the bench and the suites (validation, not the viewer).
#include "bsr/frame.hpp"

namespace bsr::validation {

// Image comparison of two frames of one size, on their RGB (OpenCV core and imgproc).
// Structural similarity (Wang et al. 2004: 11x11 Gaussian window, sigma 1.5, K1 0.01,
// K2 0.03) of the luma; 1 means identical. Throws bsr::Error for frames of different sizes.
double ssim(const Frame& a, const Frame& b);
// Root mean square difference over the three channels, in 8-bit levels.
double rmse(const Frame& a, const Frame& b);
// Peak signal to noise ratio for 8-bit images, dB (infinity for identical frames).
double psnr(const Frame& a, const Frame& b);

}  // namespace bsr::validation
