// The benchmark's Vulkan instance (framework/vk/instance.h) and chosen device, with the suite's device errors
// turned into the benchmark's.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "framework/vk/device_info.h"

namespace ser {

// No loader, driver or device matching the selector (ser::NoDeviceError, rethrown).
struct BenchNoDevice : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class BenchInstance {
 public:
  // `selector`: a device index or name substring, empty for the first device.
  // `emulation`: --ser-emulation (framework/vk/ser_emulation.h): off, auto or on.
  BenchInstance(bool validation, const std::string& selector, const std::string& emulation);
  ~BenchInstance();
  const DeviceInfo& device() const { return *device_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const DeviceInfo* device_ = nullptr;
};

}  // namespace ser
