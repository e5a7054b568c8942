// Fixture for the layer's runtime tests: an instance with VK_LAYER_SER_emulation closest to the
// application and VK_LAYER_KHRONOS_validation below it (so validation sees every command the layer
// emits), a lavapipe device with both SER extensions enabled, and small helpers.
#pragma once

#include <volk.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <mutex>
#include <span>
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
  // One primary command buffer from pool.
  VkResult allocateCommandBuffer(VkCommandBuffer* cb);
  // Submits the ended cb alone and waits for the queue.
  VkResult submitRecorded(VkCommandBuffer cb);
  // Sizes, creates and records the build of one AS; the caller frees scratch after the submit.
  Accel buildAccel(VkCommandBuffer cb, const VkAccelerationStructureGeometryKHR& geometry,
                   VkAccelerationStructureTypeKHR type, uint32_t count, uint32_t primitiveOffset, HostBuffer& scratch);
  void destroyAccel(Accel& a);
  // A BLAS of one triangle (-1,-1,0) (1,-1,0) (0,1,0), built and waited for; its inputs are freed.
  Accel buildTriangleBlas();
  // A TLAS of instances[first..], built from an instance buffer holding all of them (primitiveOffset
  // skips the first ones) and waited for; the instance buffer is freed right after the build.
  Accel buildTlas(std::span<const VkAccelerationStructureInstanceKHR> instances, uint32_t first = 0);
  // An unbuilt TLAS object in the 4096 bytes at slot * 4096 of storage (a descriptor or the layer's TLAS list
  // only needs the handle).
  VkResult createUnbuiltTlas(const HostBuffer& storage, uint32_t slot, VkAccelerationStructureKHR* out);
  // Identity transform moved to x, mask 0xFF, no flags, SBT offset 0.
  static VkAccelerationStructureInstanceKHR identityInstance(VkDeviceAddress blas, uint32_t customIndex, float x = 0.0f);
  // Raygen-stage set layout: a storage buffer at binding 0 and, with tlas, an acceleration structure at 1.
  VkResult createOutSetLayout(bool tlas, VkDescriptorSetLayout* dsl);
  // One set of such a layout from a fresh pool, binding 0 = out and (when given) binding 1 = *tlas.
  VkResult allocateOutSet(VkDescriptorSetLayout dsl, const HostBuffer& out, const VkAccelerationStructureKHR* tlas,
                          VkDescriptorPool* pool, VkDescriptorSet* set);
  VkResult createPipelineLayout(VkDescriptorSetLayout dsl, const std::vector<VkPushConstantRange>& ranges,
                                VkPipelineLayout* layout);
  // A pipeline of one raygen shader (group 0).
  VkPipeline createRaygenPipeline(VkPipelineLayout layout, const std::vector<uint32_t>& raygen);
  struct Sbt { HostBuffer buffer; VkDeviceAddress start = 0; };
  // A buffer of size bytes; group g's handle at start + g * shaderGroupBaseAlignment (start aligned).
  VkResult createSbt(VkPipeline pipeline, uint32_t groups, VkDeviceSize size, Sbt& sbt);
  // Shader writes before host reads.
  static void hostReadBarrier(VkCommandBuffer cb);
  // Frees what a raygen test made, in this order.
  void destroyRaygen(Sbt& sbt, HostBuffer& out, VkDescriptorPool dpool, VkPipeline pipeline, VkPipelineLayout layout,
                     VkDescriptorSetLayout dsl);
  // vkCreateDevice on physical with one queue of family, the extensions and the feature chain next.
  VkResult createDevice(const void* next, std::span<const char* const> extensions, VkDevice* out);
  struct ShaderStage { VkShaderStageFlagBits stage; std::vector<uint32_t> spirv; };
  // A pipeline of the stages (entry points "main"), recursion depth 1; the modules are destroyed again.
  VkPipeline createPipeline(VkPipelineLayout layout, const std::vector<ShaderStage>& stages,
                            const std::vector<VkRayTracingShaderGroupCreateInfoKHR>& groups);
  // The same with the given depth and, with dynamicStack, VK_DYNAMIC_STATE_RAY_TRACING_PIPELINE_STACK_SIZE_KHR;
  // returns vkCreateRayTracingPipelinesKHR's result. flags and next: those of the create info.
  VkResult tryCreatePipeline(VkPipelineLayout layout, const std::vector<ShaderStage>& stages,
                             const std::vector<VkRayTracingShaderGroupCreateInfoKHR>& groups, uint32_t depth,
                             bool dynamicStack, VkPipeline* out, VkPipelineCreateFlags flags = 0,
                             const void* next = nullptr);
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
  bool maintenance5 = false, nestedCommandBuffers = false;  // enabled where the device has them
  bool rtMaintenance1 = false;  // VK_KHR_ray_tracing_maintenance1 with rayTracingPipelineTraceRaysIndirect2, likewise
  VkPhysicalDeviceRayTracingPipelinePropertiesKHR rtProps{};

 public:
  static inline uint32_t validationErrors = 0;  // counted by the debug messenger
  static inline std::mutex messagesMutex;
  static inline std::vector<std::string> layerMessages;  // the emulation layer's, through the messenger
};

}  // namespace serlayer::test
