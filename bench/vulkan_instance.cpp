#include "bench/vulkan_instance.h"

#include "framework/vk/instance.h"

namespace ser {

struct BenchInstance::Impl {
  std::unique_ptr<VulkanInstance> instance;
};

BenchInstance::BenchInstance(bool validation, const std::string& selector, const std::string& emulation) {
  try {
    impl_ = std::make_unique<Impl>();
    impl_->instance = VulkanInstance::open(validation ? ValidationMode::Required : ValidationMode::Off,
                                     parseSerEmulation(emulation).value_or(SerEmulation::Off), selector);
    device_ = &impl_->instance->select(selector);
  } catch (const NoDeviceError& e) {
    throw BenchNoDevice(e.what());
  }
}

BenchInstance::~BenchInstance() = default;

}  // namespace ser
