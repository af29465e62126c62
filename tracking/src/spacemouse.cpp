#include "bsr_tracking/spacemouse.hpp"

#include <algorithm>
#include <cmath>
#include <span>

namespace bsr::tracking {

namespace {

constexpr int kRange = 350;

// The device's HID frame, the same on every model (USB HID Usage Tables, Generic Desktop X, Y,
// Z, Rx, Ry, Rz; pyspacemouse's `AxisConvention.HID`): +x right, +y toward the user, +z down,
// rotations right-handed about those axes. The viewer's frame is the Z-up one
// (pyspacemouse's `AxisConvention.Z_UP`): +x right, +y away from the user, +z up, which is the
// device frame turned 180 degrees about x, so translations and rotations alike become
// (x, -y, -z). Taken as LPS, it is the anterior view's screen: the cap pushed right moves the
// prop to the patient's left, which is screen-right in View > A.
constexpr std::array<int, 6> kZUp{1, -1, -1, 1, -1, -1};
constexpr std::array<int, 6> kInOrder{0, 1, 2, 3, 4, 5};
constexpr bool kSplit = false;  // reports 1 (tx ty tz) and 2 (rx ry rz), 7 bytes each
constexpr bool kSingle = true;  // one 13-byte report 1, tx ty tz rx ry rz

// Each model's report layout and axis order, pinned from the published per-model tables:
// pyspacemouse's `devices.toml` (github JakubAndrysek/PySpaceMouse), which gives every axis's
// report ("channel"), byte pair and sign, and spacenavd's device list (github
// FreeSpacenav/spacenavd, `src/dev.c`). In pyspacemouse's table every model reads the six axes
// from the same bytes of its layout, in the order tx ty tz rx ry rz, with the same signs, and
// spacenavd applies one axis map and one set of inversions to every device (`src/cfgfile.c`:
// `def_axmap`, `def_axinv`); so the models differ in layout only, and share kZUp. Each row
// names its source; tests/tracking/tracking_test.cpp checks each row against reports built
// from pyspacemouse's byte positions.
constexpr const char* kPy = "pyspacemouse devices.toml";
constexpr const char* kSpnav =
    "spacenavd src/dev.c (not in pyspacemouse: the SpaceNavigator's layout)";

constexpr SpaceMouseModel kModels[] = {
    {0x046d, 0xc625, "SpacePilot", kSplit, kZUp, kInOrder, kPy},
    {0x046d, 0xc626, "SpaceNavigator", kSplit, kZUp, kInOrder, kPy},
    {0x046d, 0xc627, "SpaceExplorer", kSplit, kZUp, kInOrder, kPy},
    {0x046d, 0xc628, "SpaceNavigator for Notebooks", kSplit, kZUp, kInOrder, kSpnav},
    {0x046d, 0xc629, "SpacePilot Pro", kSplit, kZUp, kInOrder, kPy},
    {0x046d, 0xc62b, "SpaceMouse Pro", kSplit, kZUp, kInOrder, kPy},
    {0x256f, 0xc62e, "SpaceMouse Wireless", kSingle, kZUp, kInOrder, kPy},
    {0x256f, 0xc632, "SpaceMouse Pro Wireless", kSingle, kZUp, kInOrder, kPy},
    {0x256f, 0xc633, "SpaceMouse Enterprise", kSingle, kZUp, kInOrder, kPy},
    {0x256f, 0xc635, "SpaceMouse Compact", kSplit, kZUp, kInOrder, kPy},
    {0x256f, 0xc638, "SpaceMouse Pro Wireless (Bluetooth)", kSingle, kZUp, kInOrder, kPy},
    {0x256f, 0xc63a, "SpaceMouse Wireless (2nd generation)", kSingle, kZUp, kInOrder, kPy},
    {0x256f, 0xc641, "SpaceMouse (USB)", kSplit, kZUp, kInOrder, kPy},
    {0x256f, 0xc652, "3Dconnexion Universal Receiver", kSingle, kZUp, kInOrder, kPy},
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

std::span<const SpaceMouseModel> known_spacemouse_models() { return kModels; }

SpaceMouseModel unlisted_spacemouse_model(std::uint16_t vendor, std::uint16_t product) {
  // Layout by vendor: in pyspacemouse's table most 0x256f models send the single report and
  // every 0x046d model the split ones. The frame is the same on every model.
  return SpaceMouseModel{vendor, product,  "3Dconnexion device", vendor == 0x256f,
                         kZUp,   kInOrder, "layout by vendor"};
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
