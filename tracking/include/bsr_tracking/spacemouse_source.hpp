#pragma once
#include <array>
#include <memory>
#include <string>

#include "bsr_tracking/hid.hpp"
#include "bsr_tracking/spacemouse.hpp"

namespace bsr::tracking {

// A SpaceMouse as a pose source: finds a 3Dconnexion device (is_spacemouse_id, HID usage page
// 1 / usage 8, the multi-axis controller interface, and no other), reads every waiting report
// on each poll, and turns the deflection into the pose of the prop it drives. The left button
// steps to the next prop (head, plane, wand). A failed read marks the prop lost, drops the
// device, and enumeration is retried at most once a second.
class SpaceMouseSource {
 public:
  explicit SpaceMouseSource(std::unique_ptr<HidBackend> backend, RateControl rate = {});

  // Reads what is waiting and advances the pose to now_s (a monotonic clock).
  Pose poll(double now_s);
  bool connected() const { return device_ != nullptr; }
  const std::string& device_name() const { return name_; }
  const std::string& prop() const;
  std::size_t enumerations() const { return enumerations_; }

 private:
  void try_connect(double now_s);

  std::unique_ptr<HidBackend> backend_;
  RateControl rate_;
  std::unique_ptr<HidDevice> device_;
  SpaceMouseModel model_;
  std::unique_ptr<SpaceMouseIntegrator> integrator_;
  std::string name_;
  double last_try_s_ = -1e9;
  std::size_t enumerations_ = 0;
  std::size_t prop_ = 0;
  std::uint32_t last_buttons_ = 0;
};

}  // namespace bsr::tracking
