#pragma once
// A rendered frame measured against the phantom's analytic truth (bsr_phantom/phantom.hpp), or, for
// data with no truth, against a reference method's frames: the figures bench reports and
// stress bounds.
#include <cstdint>
#include <limits>
#include <vector>

#include "bsr/frame.hpp"
#include "bsr/substance.hpp"
#include "bsr/volume.hpp"
#include "bsr_phantom/phantom.hpp"

namespace bsr::validation {

// Pixels at least `r` pixels inside the truth's silhouette (a square erosion): 1 inside.
std::vector<std::uint8_t> interior(const phantom::Truth& t, int r);

// The truth's colours as a frame, and four times a frame's difference from another (so that
// a few levels show).
Frame truth_image(const phantom::Truth& t);
Frame difference_image(const Frame& a, const Frame& b);

// Errors of one frame (and its identity frame, for the substances); NaN where a figure does
// not apply.
struct Errors {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double id_mismatch = kNaN, hole_px = kNaN, depth_mean = kNaN, depth_p95 = kNaN;
  double normal_mean = kNaN, normal_p95 = kNaN, rmse = kNaN, psnr = kNaN, ssim = kNaN;
  double cut_rmse = kNaN;
};

// Against the phantom's truth `t` (and `tc`, the truth of the cut view, for `cut_frame`).
// has_depth_normals: `shaded` carries depth_mm and normal (BSR's, or a VTK view's
// render_geometry; pixels without depth or normal are left out of those figures).
Errors against_truth(const Frame& shaded, const Frame& ids, bool has_depth_normals,
                     const phantom::Phantom& ph, const phantom::Truth& t, const phantom::Truth& tc,
                     const Frame& cut_frame, const Volume& v, const std::vector<Substance>& subs);

// Agreement with the reference method's frames.
Errors against_reference(const Frame& shaded, const Frame& ids, const Frame& ref_shaded,
                         const Frame& ref_ids);

}  // namespace bsr::validation
