#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bsr_tracking/pose.hpp"

namespace bsr::tracking {

// A 3Dconnexion device as this layer knows it: its USB ids, which report layout it sends,
// and the order and signs that turn its axes (the HID frame: +x right, +y toward the user,
// +z down) into the viewer's (+x right, +y away from the user, +z up, rotations right-handed;
// taken as LPS, the anterior view's screen). The table in spacemouse.cpp pins them per model
// from the published tables it names in `source`.
struct SpaceMouseModel {
  std::uint16_t vendor = 0;
  std::uint16_t product = 0;
  const char* name = "";
  bool single_report = false;  // one 13-byte report 1 (tx ty tz rx ry rz), not reports 1 and 2
  std::array<int, 6> sign{1, 1, 1, 1, 1, 1};  // applied after `axis`
  std::array<int, 6> axis{0, 1, 2, 3, 4, 5};  // which device axis feeds each viewer axis
  const char* source = "";                    // where the row's layout, order and signs are from
};

// The model with these ids, or nullptr.
const SpaceMouseModel* find_spacemouse_model(std::uint16_t vendor, std::uint16_t product);
// Every model in the table.
std::span<const SpaceMouseModel> known_spacemouse_models();
// A device is_spacemouse_id accepts but the table does not list: the viewer's frame, and the
// layout its vendor's listed models mostly send.
SpaceMouseModel unlisted_spacemouse_model(std::uint16_t vendor, std::uint16_t product);
// True for the ids this layer enumerates: vendor 0x256f (any), or 0x046d with product
// 0xc603-0xc629 or 0xc62b.
bool is_spacemouse_id(std::uint16_t vendor, std::uint16_t product);

// The device's latest axes (-350..350, clamped) and buttons, from its raw HID reports.
struct SpaceMouseState {
  std::array<int, 6> axes{};  // tx ty tz rx ry rz, device order and signs
  std::uint32_t buttons = 0;
  bool changed_buttons = false;
};

// Applies one report (its first byte the report id) to the state. Returns false, leaving the
// state untouched, for a report too short for its id, an unknown id, or one longer than 64
// bytes (no 3Dconnexion report is).
bool apply_report(const SpaceMouseModel& model, const std::uint8_t* data, std::size_t size,
                  SpaceMouseState& state);

// Rate control: the deflection is a velocity, integrated over a monotonic clock into a pose
// increment. A dead zone keeps a resting cap still; dt is clamped so a stalled frame does not
// jump; the last velocity is held while the cap stays deflected and drops to zero when no
// report came for `report_timeout_s` (an unplugged device stops its prop).
struct RateControl {
  int dead_zone = 12;           // of 350
  double mm_per_s = 120.0;      // at full deflection
  double degrees_per_s = 90.0;  // at full deflection
  double max_dt_s = 0.05;
  double report_timeout_s = 0.25;
};

class SpaceMouseIntegrator {
 public:
  explicit SpaceMouseIntegrator(const SpaceMouseModel& model, RateControl rate = {});

  // A report arrived at `now_s`; returns false if it was refused.
  bool on_report(const std::uint8_t* data, std::size_t size, double now_s);
  // The device stopped answering (hid_read < 0): velocity zero at once.
  void on_disconnect();
  // Advances the driven pose to `now_s` and returns it (Valid, or Stale once reports timed out).
  Pose advance(double now_s);
  const SpaceMouseState& state() const { return state_; }
  // The viewer-frame velocity the last report set: mm/s and degrees/s.
  std::array<double, 6> velocity() const { return velocity_; }
  void set_pose(const Pose& p) { pose_ = p; }

 private:
  void update_velocity();

  SpaceMouseModel model_;
  RateControl rate_;
  SpaceMouseState state_;
  std::array<double, 6> velocity_{};
  double last_report_s_ = -1.0;
  double last_advance_s_ = -1.0;
  Pose pose_;
};

}  // namespace bsr::tracking
