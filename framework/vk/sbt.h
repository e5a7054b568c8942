// Shader binding table: records of group handles plus per-record data (shader records), laid out within
// the device's handle size, handle alignment, base alignment and maximum stride.
#pragma once

#include <cstdint>
#include <vector>

#include <volk.h>

#include "framework/vk/buffer.h"

namespace ser {

class Device;
class RtPipeline;

struct SbtRecord {
  uint32_t group;             // shader group index in the pipeline
  std::vector<uint8_t> data;  // the shader record, read through shaderRecordEXT
};

struct SbtDesc {
  SbtRecord raygen;
  std::vector<SbtRecord> miss;
  std::vector<SbtRecord> hit;
  std::vector<SbtRecord> callable;
};

// Record layout of one SBT region: pure arithmetic, unit-tested apart from any device.
struct SbtRegionLayout {
  VkDeviceSize stride = 0;
  VkDeviceSize size = 0;
};
// Stride is the handle plus the largest record data, rounded up to the handle alignment; the region's size
// is rounded up to the base alignment so the next region starts aligned. Throws NotSupportedError when the
// stride exceeds maxShaderGroupStride (VUID-vkCmdTraceRaysKHR-stride-04041).
SbtRegionLayout layoutSbtRegion(size_t records, size_t maxDataBytes, uint32_t handleSize, uint32_t handleAlignment,
                                uint32_t baseAlignment, uint32_t maxStride);

class Sbt {
 public:
  Sbt(Device& device, const RtPipeline& pipeline, const SbtDesc& desc);

  const VkStridedDeviceAddressRegionKHR& raygen() const { return regions_[0]; }
  const VkStridedDeviceAddressRegionKHR& miss() const { return regions_[1]; }
  const VkStridedDeviceAddressRegionKHR& hit() const { return regions_[2]; }
  const VkStridedDeviceAddressRegionKHR& callable() const { return regions_[3]; }

 private:
  Buffer buffer_;
  VkStridedDeviceAddressRegionKHR regions_[4]{};
};

// Records a vkCmdTraceRaysKHR over the whole SBT.
void traceRays(VkCommandBuffer cmd, const Sbt& sbt, uint32_t width, uint32_t height = 1, uint32_t depth = 1);

}  // namespace ser
