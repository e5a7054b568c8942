#include "bench/vulkan_instance.h"

#include "framework/vk/instance.h"

namespace ser {

struct BenchInstance::Impl {
  explicit Impl(bool validation) : instance(validation ? ValidationMode::Required : ValidationMode::Off) {}
  Instance instance;
};

BenchInstance::BenchInstance(bool validation, const std::string& selector) {
  try {
    impl_ = std::make_unique<Impl>(validation);
    device_ = &impl_->instance.select(selector);
  } catch (const NoDeviceError& e) {
    throw BenchNoDevice(e.what());
  }
}

BenchInstance::~BenchInstance() = default;

}  // namespace ser
