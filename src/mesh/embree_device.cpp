#include "mesh/embree_device.h"

#include <fmt/format.h>

#include <stdexcept>

namespace deflect {

RTCDevice embree_device() {
  static const RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (!d) throw std::runtime_error(fmt::format("cannot start Embree (error {})", static_cast<int>(rtcGetDeviceError(nullptr))));
    return d;
  }();
  return device;
}

void check_embree(const std::string& what) {
  const RTCError error = rtcGetDeviceError(embree_device());
  if (error != RTC_ERROR_NONE)
    throw std::runtime_error(fmt::format("Embree failed while {} (error {})", what, static_cast<int>(error)));
}

}  // namespace deflect
