#include <hidapi/hidapi.h>

#include <cwchar>

#include "bsr/error.hpp"
#include "bsr_tracking/hid.hpp"

namespace bsr::tracking {

namespace {

std::string narrow(const wchar_t* w) {
  std::string out;
  for (; w && *w; ++w) out += *w < 128 ? static_cast<char>(*w) : '?';
  return out;
}

class HidapiDevice : public HidDevice {
 public:
  explicit HidapiDevice(hid_device* d) : device_(d) {}
  ~HidapiDevice() override { hid_close(device_); }
  HidapiDevice(const HidapiDevice&) = delete;
  HidapiDevice& operator=(const HidapiDevice&) = delete;
  int read(std::uint8_t* buffer, std::size_t size, int timeout_ms) override {
    return hid_read_timeout(device_, buffer, size, timeout_ms);
  }

 private:
  hid_device* device_;
};

class HidapiBackend : public HidBackend {
 public:
  HidapiBackend() {
    if (hid_init() != 0) throw Error("hidapi: hid_init failed");
  }
  ~HidapiBackend() override { hid_exit(); }
  HidapiBackend(const HidapiBackend&) = delete;
  HidapiBackend& operator=(const HidapiBackend&) = delete;

  std::vector<HidDeviceInfo> enumerate() override {
    std::vector<HidDeviceInfo> out;
    hid_device_info* list = hid_enumerate(0, 0);
    for (hid_device_info* d = list; d; d = d->next) {
      HidDeviceInfo i;
      i.path = d->path ? d->path : "";
      i.vendor = d->vendor_id;
      i.product = d->product_id;
      i.usage_page = d->usage_page;
      i.usage = d->usage;
      i.product_name = narrow(d->product_string);
      out.push_back(std::move(i));
    }
    hid_free_enumeration(list);
    return out;
  }

  std::unique_ptr<HidDevice> open(const HidDeviceInfo& info) override {
    hid_device* d = hid_open_path(info.path.c_str());
    if (!d) return nullptr;
    return std::make_unique<HidapiDevice>(d);
  }
};

}  // namespace

std::unique_ptr<HidBackend> make_hidapi_backend() { return std::make_unique<HidapiBackend>(); }

}  // namespace bsr::tracking
