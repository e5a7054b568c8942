#include "layer/tests/e2e/e2e_device.h"

#include <memory>

#include "framework/vk/instance.h"

namespace ser {

const DeviceInfo* e2eDevice() {
  static const std::unique_ptr<VulkanInstance> instance =
      std::make_unique<VulkanInstance>(ValidationMode::Required, EmulationLayer::Auto);
  for (const DeviceInfo& d : instance->devices())
    if (d.driverId == VK_DRIVER_ID_MESA_LLVMPIPE) return &d;
  return nullptr;
}

}  // namespace ser
