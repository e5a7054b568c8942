#include "framework/vk/check.h"

#include <vulkan/vk_enum_string_helper.h>

namespace ser {

std::string vkResultName(VkResult result) { return string_VkResult(result); }

void throwVulkanError(const char* call, VkResult result, const char* file, int line) {
  std::string where = file;
  if (auto slash = where.rfind("framework/"); slash != std::string::npos) where = where.substr(slash);
  throw VulkanError(std::string(call) + " returned " + vkResultName(result) + " (" + where + ":" +
                        std::to_string(line) + ")",
                    result);
}

}  // namespace ser
