// Vulkan error handling: a failed call throws VulkanError naming the call and the VkResult, which the case
// adapter turns into a Fail (or a Crash for VK_ERROR_DEVICE_LOST) with that message.
#pragma once

#include <stdexcept>
#include <string>

#include <volk.h>

namespace ser {

struct VulkanError : std::runtime_error {
  VulkanError(const std::string& what, VkResult result) : std::runtime_error(what), result(result) {}
  VkResult result;
};

// Thrown when the device turns out to lack something only discovered late (NotSupported, not Fail).
struct NotSupportedError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string vkResultName(VkResult result);
[[noreturn]] void throwVulkanError(const char* call, VkResult result, const char* file, int line);

}  // namespace ser

#define SER_VK(call)                                                                   \
  do {                                                                                 \
    VkResult ser_vk_result_ = (call);                                                  \
    if (ser_vk_result_ != VK_SUCCESS)                                                  \
      ::ser::throwVulkanError(#call, ser_vk_result_, __FILE__, __LINE__);              \
  } while (0)
