#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace bsr::tracking {

// What a HID enumeration reports about one interface.
struct HidDeviceInfo {
  std::string path;
  std::uint16_t vendor = 0;
  std::uint16_t product = 0;
  std::uint16_t usage_page = 0;
  std::uint16_t usage = 0;
  std::string product_name;
};

// One open HID interface. read() returns the bytes of one report, 0 when none came within
// the timeout, and a negative number once the device is gone.
class HidDevice {
 public:
  virtual ~HidDevice() = default;
  virtual int read(std::uint8_t* buffer, std::size_t size, int timeout_ms) = 0;
};

// The HID layer behind the SpaceMouse source: hidapi on a real machine, a fake in tests.
class HidBackend {
 public:
  virtual ~HidBackend() = default;
  virtual std::vector<HidDeviceInfo> enumerate() = 0;
  // nullptr when the interface cannot be opened (permissions, gone).
  virtual std::unique_ptr<HidDevice> open(const HidDeviceInfo& info) = 0;
};

// hidapi (its hidraw implementation, Debian libhidapi-dev). Throws bsr::Error if hidapi cannot
// initialise.
std::unique_ptr<HidBackend> make_hidapi_backend();

}  // namespace bsr::tracking
