#include "bsr_tracking/spacemouse.hpp"

#include <algorithm>
#include <cmath>

namespace bsr::tracking {

namespace {

constexpr int kRange = 350;

// Models by id. The older ones (0x046d products) send reports 1-3; the newer 0x256f ones a
// single 13-byte report 1. No device was at hand to record each model's axis directions, so
// every model passes its axes through unchanged (identity signs and order); a model's row is
// where its measured signs go, pinned by a test with its recorded bytes.
constexpr SpaceMouseModel kModels[] = {
    {0x046d, 0xc626, "SpaceNavigator", false, {1, 1, 1, 1, 1, 1}, {0, 1, 2, 3, 4, 5}},
    {0x046d, 0xc628, "SpaceNavigator for Notebooks", false, {1, 1, 1, 1, 1, 1}, {0, 1, 2, 3, 4, 5}},
    {0x046d, 0xc627, "SpaceExplorer", false, {1, 1, 1, 1, 1, 1}, {0, 1, 2, 3, 4, 5}},
    {0x256f, 0xc635, "SpaceMouse Compact", true, {1, 1, 1, 1, 1, 1}, {0, 1, 2, 3, 4, 5}},
    {0x256f,
     0xc652,
     "SpaceMouse Wireless (receiver)",
     true,
     {1, 1, 1, 1, 1, 1},
     {0, 1, 2, 3, 4, 5}},
};

int le16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
}

int clamp_axis(int v) { return std::clamp(v, -kRange, kRange); }

}  // namespace

bool is_spacemouse_id(std::uint16_t vendor, std::uint16_t product) {
  if (vendor == 0x256f) return true;
  return vendor == 0x046d && ((product >= 0xc603 && product <= 0xc629) || product == 0xc62b);
}

const SpaceMouseModel* find_spacemouse_model(std::uint16_t vendor, std::uint16_t product) {
  for (const auto& m : kModels) {
    if (m.vendor == vendor && m.product == product) return &m;
  }
  return nullptr;
}

bool apply_report(const SpaceMouseModel& model, const std::uint8_t* data, std::size_t size,
                  SpaceMouseState& state) {
  if (!data || size < 1 || size > 64) return false;
  const std::uint8_t id = data[0];
  SpaceMouseState next = state;
  next.changed_buttons = false;
  if (id == 1 && model.single_report) {
    if (size < 13) return false;
    for (std::size_t a = 0; a < 6; ++a) next.axes[a] = clamp_axis(le16(data + 1 + 2 * a));
  } else if (id == 1 || id == 2) {
    if (size < 7) return false;
    const std::size_t base = id == 1 ? 0 : 3;
    for (std::size_t a = 0; a < 3; ++a) next.axes[base + a] = clamp_axis(le16(data + 1 + 2 * a));
  } else if (id == 3) {
    if (size < 2) return false;
    std::uint32_t b = 0;
    for (std::size_t i = 1; i < std::min<std::size_t>(size, 5); ++i)
      b |= std::uint32_t{data[i]} << (8 * (i - 1));
    next.changed_buttons = b != state.buttons;
    next.buttons = b;
  } else {
    return false;
  }
  state = next;
  return true;
}

SpaceMouseIntegrator::SpaceMouseIntegrator(const SpaceMouseModel& model, RateControl rate)
    : model_(model), rate_(rate) {
  pose_.status = PoseStatus::Valid;
}

void SpaceMouseIntegrator::update_velocity() {
  for (std::size_t v = 0; v < 6; ++v) {
    const int raw = state_.axes[static_cast<std::size_t>(model_.axis[v])] * model_.sign[v];
    // Past the dead zone the response starts from zero, so leaving it does not jump.
    const int mag = std::max(0, std::abs(raw) - rate_.dead_zone);
    const double unit = static_cast<double>(mag) / (kRange - rate_.dead_zone) * (raw < 0 ? -1 : 1);
    velocity_[v] = unit * (v < 3 ? rate_.mm_per_s : rate_.degrees_per_s);
  }
}

bool SpaceMouseIntegrator::on_report(const std::uint8_t* data, std::size_t size, double now_s) {
  if (!apply_report(model_, data, size, state_)) return false;
  last_report_s_ = now_s;
  update_velocity();
  return true;
}

void SpaceMouseIntegrator::on_disconnect() {
  state_.axes.fill(0);
  velocity_.fill(0.0);
  last_report_s_ = -1.0;
  pose_.status = PoseStatus::Lost;
}

Pose SpaceMouseIntegrator::advance(double now_s) {
  if (last_advance_s_ < 0.0) last_advance_s_ = now_s;
  const double dt = std::clamp(now_s - last_advance_s_, 0.0, rate_.max_dt_s);
  last_advance_s_ = now_s;
  const bool timed_out = last_report_s_ < 0.0 || now_s - last_report_s_ > rate_.report_timeout_s;
  if (timed_out) velocity_.fill(0.0);
  if (pose_.status == PoseStatus::Lost && !timed_out) pose_.status = PoseStatus::Valid;
  if (dt > 0.0 && !timed_out) {
    pose_.translation += dt * glm::dvec3(velocity_[0], velocity_[1], velocity_[2]);
    const glm::dvec3 w(velocity_[3], velocity_[4], velocity_[5]);
    const double speed = glm::length(w);
    if (speed > 0.0) {
      const glm::dquat inc = glm::angleAxis(glm::radians(speed * dt), w / speed);
      pose_.rotation = glm::normalize(inc * pose_.rotation);
    }
  }
  pose_.time_s = now_s;
  if (pose_.status != PoseStatus::Lost) {
    pose_.status = timed_out && last_report_s_ >= 0.0 ? PoseStatus::Stale : PoseStatus::Valid;
  }
  return pose_;
}

}  // namespace bsr::tracking
