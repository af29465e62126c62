#include "bsr_tracking/spacemouse_source.hpp"

#include <optional>
#include <utility>

namespace bsr::tracking {

namespace {

const std::array<std::string, 3> kProps = {"head", "plane", "wand"};

}  // namespace

SpaceMouseSource::SpaceMouseSource(std::unique_ptr<HidBackend> backend, RateControl rate)
    : backend_(std::move(backend)), rate_(rate) {}

const std::string& SpaceMouseSource::prop() const { return kProps[prop_]; }

void SpaceMouseSource::try_connect(double now_s) {
  if (now_s - last_try_s_ < 1.0) return;
  last_try_s_ = now_s;
  ++enumerations_;
  for (const HidDeviceInfo& info : backend_->enumerate()) {
    if (!is_spacemouse_id(info.vendor, info.product)) continue;
    // The multi-axis controller interface only: the receivers also expose a keyboard and
    // a mouse interface whose reports would be misread as axes.
    if (info.usage_page != 1 || info.usage != 8) continue;
    auto device = backend_->open(info);
    if (!device) continue;
    if (const SpaceMouseModel* known = find_spacemouse_model(info.vendor, info.product)) {
      model_ = *known;
    } else {
      model_ = unlisted_spacemouse_model(info.vendor, info.product);
    }
    // A re-plugged device carries on from where its prop was left, not from the origin.
    std::optional<Pose> held;
    if (integrator_) held = integrator_->advance(now_s);
    integrator_ = std::make_unique<SpaceMouseIntegrator>(model_, rate_);
    if (held) {
      held->status = PoseStatus::Valid;
      integrator_->set_pose(*held);
    }
    device_ = std::move(device);
    name_ = info.product_name.empty() ? model_.name : info.product_name;
    return;
  }
}

Pose SpaceMouseSource::poll(double now_s) {
  if (!device_) try_connect(now_s);
  if (!device_) {
    Pose lost = integrator_ ? integrator_->advance(now_s) : Pose{};
    lost.status = PoseStatus::Lost;
    lost.time_s = now_s;
    return lost;
  }
  std::uint8_t buffer[64];
  for (int guard = 0; guard < 256; ++guard) {  // drain, but never spin forever
    const int n = device_->read(buffer, sizeof buffer, 0);
    if (n == 0) break;
    if (n < 0) {
      integrator_->on_disconnect();
      device_.reset();
      last_try_s_ = -1e9;  // look for it again on the next poll
      return integrator_->advance(now_s);
    }
    integrator_->on_report(buffer, static_cast<std::size_t>(n), now_s);
    const std::uint32_t b = integrator_->state().buttons;
    if ((b & 1u) && !(last_buttons_ & 1u)) prop_ = (prop_ + 1) % kProps.size();
    last_buttons_ = b;
  }
  return integrator_->advance(now_s);
}

}  // namespace bsr::tracking
