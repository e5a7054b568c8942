// The Vulkan instance: loader through volk, the Khronos validation layer when asked for, and the list of
// physical devices with their DeviceInfo.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <volk.h>

#include "framework/vk/device_info.h"

namespace ser {

enum class ValidationMode { Off, Auto, Required };

// No loader, no ICD, or no physical device: the runner exits with a distinct code.
struct NoDeviceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Instance {
 public:
  explicit Instance(ValidationMode validation);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  VkInstance handle() const { return instance_; }
  bool validationEnabled() const { return validation_; }
  const std::vector<DeviceInfo>& devices() const { return devices_; }
  // --device: an index, or a case-insensitive substring of the device name. Empty: the first device.
  const DeviceInfo& select(const std::string& selector) const;

 private:
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  bool validation_ = false;
  std::vector<DeviceInfo> devices_;
};

}  // namespace ser
