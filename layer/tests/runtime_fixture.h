// Fixture for the layer's runtime tests: an instance with VK_LAYER_SER_emulation closest to the
// application and VK_LAYER_KHRONOS_validation below it (so validation sees every command the layer
// emits), a lavapipe device with both SER extensions enabled, and small helpers.
#pragma once

#include <volk.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace serlayer::test {

struct HostBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceAddress address = 0;
  void* mapped = nullptr;
  VkDeviceSize size = 0;
};

struct Accel {
  HostBuffer storage;
  VkAccelerationStructureKHR as = VK_NULL_HANDLE;
  VkDeviceAddress address = 0;
};

class RuntimeTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  // Host-visible, coherent, with a device address.
  HostBuffer createBuffer(VkDeviceSize size, VkBufferUsageFlags usage);
  void destroy(HostBuffer& b);
  // Records with fn into a fresh command buffer, submits and waits.
  void submitAndWait(const std::function<void(VkCommandBuffer)>& fn);
  // Sizes, creates and records the build of one AS; the caller frees scratch after the submit.
  Accel buildAccel(VkCommandBuffer cb, const VkAccelerationStructureGeometryKHR& geometry,
                   VkAccelerationStructureTypeKHR type, uint32_t count, uint32_t primitiveOffset, HostBuffer& scratch);
  void destroyAccel(Accel& a);
  struct ShaderStage { VkShaderStageFlagBits stage; std::vector<uint32_t> spirv; };
  // A pipeline of the stages (entry points "main"), recursion depth 1; the modules are destroyed again.
  VkPipeline createPipeline(VkPipelineLayout layout, const std::vector<ShaderStage>& stages,
                            const std::vector<VkRayTracingShaderGroupCreateInfoKHR>& groups);
  static VkRayTracingShaderGroupCreateInfoKHR group(VkRayTracingShaderGroupTypeKHR type, uint32_t general,
                                                    uint32_t closestHit = VK_SHADER_UNUSED_KHR,
                                                    uint32_t intersection = VK_SHADER_UNUSED_KHR);
  std::vector<uint32_t> compile(const std::string& glsl, VkShaderStageFlagBits stage);
  template <typename F>
  F hook(const char* name) {
    return reinterpret_cast<F>(vkGetDeviceProcAddr(device, name));
  }

  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  uint32_t family = 0;
  VkCommandPool pool = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  bool validation = false;
  VkPhysicalDeviceRayTracingPipelinePropertiesKHR rtProps{};

 public:
  static inline uint32_t validationErrors = 0;  // counted by the debug messenger
};

}  // namespace serlayer::test
