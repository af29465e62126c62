#pragma once
#include "bsr_tracking/pose.hpp"

namespace bsr::tracking {

// The One Euro filter (Casiez, Roussel and Vogel, CHI 2012) on a pose: a low-pass whose cutoff
// rises with speed, so a still prop stops jittering and a moving one does not lag.
// cutoff = min_cutoff + beta * |speed|, alpha = 1 / (1 + tau / dt), tau = 1 / (2 pi cutoff).
// Translation per axis; rotation as quaternions aligned to the previous estimate's hemisphere
// (q and -q are one rotation) and blended by slerp with the same alpha rule on angular speed.
struct OneEuroParameters {
  double min_cutoff_hz = 1.0;  // jitter at rest
  double beta = 0.007;         // per mm/s (translation) or degree/s (rotation): lag in motion
  double derivative_cutoff_hz = 1.0;
};

class OneEuroPoseFilter {
 public:
  explicit OneEuroPoseFilter(OneEuroParameters translation = {},
                             OneEuroParameters rotation = {1.0, 0.02, 1.0});

  // Filters a usable pose (others pass through untouched and do not disturb the state).
  // A time step of zero or less returns the previous estimate: never NaN.
  Pose filter(const Pose& input);
  void reset();

 private:
  OneEuroParameters pt_, pr_;
  bool primed_ = false;
  double last_time_ = 0.0;
  glm::dvec3 t_hat_{0.0}, dt_hat_{0.0};
  glm::dquat q_hat_{1.0, 0.0, 0.0, 0.0};
  double angular_speed_hat_ = 0.0;
  Pose last_;
};

}  // namespace bsr::tracking
