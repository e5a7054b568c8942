#include "framework/vk/sbt.h"

#include <algorithm>
#include <cstring>

#include "framework/vk/check.h"
#include "framework/vk/device.h"
#include "framework/vk/rt_pipeline.h"

namespace ser {

namespace {

VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }

size_t maxData(const std::vector<SbtRecord>& records) {
  size_t m = 0;
  for (const auto& r : records) m = std::max(m, r.data.size());
  return m;
}

}  // namespace

SbtRegionLayout layoutSbtRegion(size_t records, size_t maxDataBytes, uint32_t handleSize, uint32_t handleAlignment,
                                uint32_t baseAlignment, uint32_t maxStride) {
  if (records == 0) return {};
  SbtRegionLayout l;
  l.stride = alignUp(handleSize + maxDataBytes, handleAlignment);
  if (l.stride > maxStride)
    throw NotSupportedError("a shader binding table stride of " + std::to_string(l.stride) +
                            " bytes exceeds maxShaderGroupStride " + std::to_string(maxStride));
  l.size = alignUp(l.stride * records, baseAlignment);
  return l;
}

Sbt::Sbt(Device& device, const RtPipeline& pipeline, const SbtDesc& desc) {
  const auto& lim = device.info().rayTracing.value();
  const std::vector<SbtRecord> raygen = {desc.raygen};
  const std::vector<SbtRecord>* regions[4] = {&raygen, &desc.miss, &desc.hit, &desc.callable};
  SbtRegionLayout layouts[4];
  VkDeviceSize offsets[4], total = 0;
  for (int i = 0; i < 4; ++i) {
    layouts[i] = layoutSbtRegion(regions[i]->size(), maxData(*regions[i]), lim.shaderGroupHandleSize,
                                 lim.shaderGroupHandleAlignment, lim.shaderGroupBaseAlignment,
                                 lim.maxShaderGroupStride);
    offsets[i] = total;
    total += layouts[i].size;
  }
  // The base address itself must be aligned too: over-allocate and start at the first aligned byte.
  buffer_ = Buffer(device, total + lim.shaderGroupBaseAlignment,
                   VK_BUFFER_USAGE_SHADER_BINDING_TABLE_BIT_KHR);
  buffer_.fill(0);
  const VkDeviceAddress base = alignUp(buffer_.address(), lim.shaderGroupBaseAlignment);
  const VkDeviceSize skew = base - buffer_.address();
  for (int i = 0; i < 4; ++i) {
    for (size_t r = 0; r < regions[i]->size(); ++r) {
      const SbtRecord& rec = (*regions[i])[r];
      if (rec.group >= pipeline.desc().groupCount()) throw std::logic_error("SBT record names a missing group");
      const VkDeviceSize at = skew + offsets[i] + r * layouts[i].stride;
      buffer_.write(pipeline.handles().data() + size_t(rec.group) * lim.shaderGroupHandleSize,
                    lim.shaderGroupHandleSize, at);
      if (!rec.data.empty()) buffer_.write(rec.data.data(), rec.data.size(), at + lim.shaderGroupHandleSize);
    }
    if (layouts[i].size) regions_[i] = {base + offsets[i], layouts[i].stride, layouts[i].stride * regions[i]->size()};
  }
  // VUID-vkCmdTraceRaysKHR-size-04023: the raygen region's size equals its stride.
  regions_[0].size = regions_[0].stride;
}

void traceRays(VkCommandBuffer cmd, const Sbt& sbt, uint32_t width, uint32_t height, uint32_t depth) {
  vkCmdTraceRaysKHR(cmd, &sbt.raygen(), &sbt.miss(), &sbt.hit(), &sbt.callable(), width, height, depth);
}

}  // namespace ser
