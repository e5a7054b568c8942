// The one descriptor layout every suite shader uses: set 0, a TLAS and storage buffers at the bindings a
// case chooses, visible to every ray tracing stage; plus the pipeline layout built on it.
#pragma once

#include <memory>
#include <vector>

#include <volk.h>

namespace ser {

class Device;
class Buffer;

class Bindings {
 public:
  Bindings& accelerationStructure(uint32_t binding, VkAccelerationStructureKHR tlas);
  Bindings& storageBuffer(uint32_t binding, const Buffer& buffer);

 private:
  friend class DescriptorSet;
  friend class DescriptorLayout;
  struct Entry {
    uint32_t binding;
    VkDescriptorType type;
    VkAccelerationStructureKHR tlas;
    VkBuffer buffer;
  };
  std::vector<Entry> entries_;
};

// The set layout and pipeline layout for one shape of Bindings (binding numbers and types). Pipelines
// keep a pointer to the layout they were made with, so it lives as long as they are shared.
class DescriptorLayout {
 public:
  DescriptorLayout(Device& device, const Bindings& shape, uint32_t pushConstantBytes = 0);
  ~DescriptorLayout();
  DescriptorLayout(const DescriptorLayout&) = delete;
  DescriptorLayout& operator=(const DescriptorLayout&) = delete;

  VkDescriptorSetLayout setLayout() const { return layout_; }
  VkPipelineLayout pipelineLayout() const { return pipelineLayout_; }

 private:
  VkDevice device_;
  VkDescriptorSetLayout layout_ = VK_NULL_HANDLE;
  VkPipelineLayout pipelineLayout_ = VK_NULL_HANDLE;
};

class DescriptorSet {
 public:
  // A set with a layout of its own.
  DescriptorSet(Device& device, const Bindings& bindings, uint32_t pushConstantBytes = 0);
  // A set of a shared layout; `bindings` must have the layout's shape.
  DescriptorSet(Device& device, std::shared_ptr<const DescriptorLayout> layout, const Bindings& bindings);
  ~DescriptorSet();
  DescriptorSet(const DescriptorSet&) = delete;
  DescriptorSet& operator=(const DescriptorSet&) = delete;

  VkPipelineLayout pipelineLayout() const { return layout_->pipelineLayout(); }
  const std::shared_ptr<const DescriptorLayout>& layout() const { return layout_; }
  void bind(VkCommandBuffer cmd) const;

 private:
  VkDevice device_;
  std::shared_ptr<const DescriptorLayout> layout_;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

inline constexpr VkShaderStageFlags kRayTracingStages =
    VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_MISS_BIT_KHR | VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR |
    VK_SHADER_STAGE_ANY_HIT_BIT_KHR | VK_SHADER_STAGE_INTERSECTION_BIT_KHR | VK_SHADER_STAGE_CALLABLE_BIT_KHR;

}  // namespace ser
