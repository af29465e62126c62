#include "bsr_tracking/one_euro_filter.hpp"

#include <algorithm>
#include <cmath>

namespace bsr::tracking {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The exponential smoothing factor for a cutoff frequency at time step dt > 0.
double alpha(double cutoff_hz, double dt) {
  const double tau = 1.0 / (2.0 * kPi * std::max(cutoff_hz, 1e-9));
  return 1.0 / (1.0 + tau / dt);
}

}  // namespace

OneEuroPoseFilter::OneEuroPoseFilter(OneEuroParameters translation, OneEuroParameters rotation)
    : pt_(translation), pr_(rotation) {}

void OneEuroPoseFilter::reset() { primed_ = false; }

Pose OneEuroPoseFilter::filter(const Pose& in) {
  if (!in.usable()) return in;
  if (!primed_) {
    primed_ = true;
    last_time_ = in.time_s;
    t_hat_ = in.translation;
    dt_hat_ = glm::dvec3(0.0);
    q_hat_ = in.rotation;
    angular_speed_hat_ = 0.0;
    last_ = in;
    return in;
  }
  const double dt = in.time_s - last_time_;
  if (!(dt > 0.0)) return last_;  // a repeated or out-of-order timestamp: no new information
  last_time_ = in.time_s;

  // Translation: speed, its low-pass, the adaptive cutoff, then the value's low-pass.
  const glm::dvec3 speed = (in.translation - t_hat_) / dt;
  const double ad = alpha(pt_.derivative_cutoff_hz, dt);
  dt_hat_ = dt_hat_ + ad * (speed - dt_hat_);
  const double at = alpha(pt_.min_cutoff_hz + pt_.beta * glm::length(dt_hat_), dt);
  t_hat_ = t_hat_ + at * (in.translation - t_hat_);

  // Rotation: the same rule on angular speed (degrees per second), slerp toward the input.
  glm::dquat q = in.rotation;
  if (glm::dot(q, q_hat_) < 0.0) q = -q;
  const double cos_half = std::clamp(std::abs(glm::dot(q, q_hat_)), 0.0, 1.0);
  const double angle_deg = 2.0 * std::acos(cos_half) * 180.0 / kPi;
  const double ar_d = alpha(pr_.derivative_cutoff_hz, dt);
  angular_speed_hat_ += ar_d * (angle_deg / dt - angular_speed_hat_);
  const double ar = alpha(pr_.min_cutoff_hz + pr_.beta * angular_speed_hat_, dt);
  q_hat_ = glm::normalize(glm::slerp(q_hat_, q, ar));

  Pose out = in;
  out.translation = t_hat_;
  out.rotation = q_hat_;
  last_ = out;
  return out;
}

}  // namespace bsr::tracking
