// vkCmdTraceRays(Indirect,Indirect2)KHR of a lowered pipeline: a DispatchInfo block and its AS entry table for
// this dispatch, a barrier after the lowered traces before it, the layer's set (the DispatchInfo address) bound, and
// a dynamic stack size raised by what the layer's own traces add; the queue's side buffer, the AS entries, the
// selector and the TLAS list are written at submit (submit.cpp). An Indirect2 trace's SBT regions are copied into
// its DispatchInfo on the device, from its command.
#include <algorithm>
#include <cstddef>
#include <cstring>

#include "runtime/intercepts.h"
#include "runtime/state.h"
#include "runtime/stats.h"

namespace serlayer::rt {

uint32_t selectorRecordsFor(uint32_t hitRecords);  // selector.cpp
uint32_t liveTlasCount(const DeviceData& dev);     // submit.cpp

static_assert(offsetof(VkTraceRaysIndirectCommand2KHR, missShaderBindingTableAddress) == di::kIndirect2SbtOffset);
static_assert(offsetof(VkTraceRaysIndirectCommand2KHR, missShaderBindingTableStride) ==
              di::kIndirect2SbtOffset + 4 * (di::kMissStride - di::kSbtRegions));
static_assert(offsetof(VkTraceRaysIndirectCommand2KHR, hitShaderBindingTableAddress) ==
              di::kIndirect2SbtOffset + 4 * (di::kHitBase - di::kSbtRegions));
static_assert(offsetof(VkTraceRaysIndirectCommand2KHR, hitShaderBindingTableSize) ==
              di::kIndirect2SbtOffset + 4 * (di::kHitSize - di::kSbtRegions));
static_assert(offsetof(VkTraceRaysIndirectCommand2KHR, callableShaderBindingTableAddress) ==
              di::kIndirect2SbtOffset + 4 * di::kSbtRegionWords);

namespace {

// The side buffer is the queue's, shared by every lowered trace submitted to it (submit.cpp): this trace's
// shaders use it after every earlier one's, in this command buffer or an earlier submission (a barrier's first
// scope holds everything before it in submission order). Only lowered traces get it. After an Indirect2 trace's
// copy (copied): its writes before the shaders' reads, and the trace's DRAW_INDIRECT stage after the copy, so that
// the application's barrier from that stage, before it writes the command again, also waits for the copy's read.
void orderAfterEarlierTraces(DeviceData& dev, VkCommandBuffer cb, bool copied) {
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | (copied ? VK_ACCESS_TRANSFER_WRITE_BIT : 0);
  mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
  const VkPipelineStageFlags rt = VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR;
  dev.vt.CmdPipelineBarrier(cb, rt | (copied ? VK_PIPELINE_STAGE_TRANSFER_BIT : 0),
                            rt | (copied ? VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT : 0), 0, 1, &mb, 0, nullptr, 0, nullptr);
}

// The miss and hit regions of an Indirect2 trace into its DispatchInfo (words kSbtRegions..), from the command.
// The application made its writes of the command visible to the indirect read at DRAW_INDIRECT (Vulkan,
// vkCmdTraceRaysIndirect2KHR), so the copy's read is chained after that stage; RAY_TRACING_SHADER and TRANSFER
// order the copy after an earlier execution of this command buffer, whose shaders read and whose copy wrote the
// same words.
bool copyRegions(DeviceData& dev, VkCommandBuffer cb, CmdState& cmd, VkDeviceAddress indirect, const Slice& info) {
  VkBuffer src = VK_NULL_HANDLE;
  VkDeviceSize srcOffset = 0;
  const VkDeviceSize bytes = 4 * di::kSbtRegionWords;
  if (!dev.resolveAddress(indirect + di::kIndirect2SbtOffset, bytes, src, srcOffset, VK_BUFFER_USAGE_2_TRANSFER_SRC_BIT)) {
    cmd.fail("vkCmdTraceRaysIndirect2KHR of an SER pipeline: its indirect command at " + hex(indirect) +
             " is in no buffer of the device created with VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT (the emulation copies "
             "the command's shader binding table regions from it)");
    return false;
  }
  VkMemoryBarrier before{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  before.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  before.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  dev.vt.CmdPipelineBarrier(cb,
                            VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR |
                                VK_PIPELINE_STAGE_TRANSFER_BIT,
                            VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &before, 0, nullptr, 0, nullptr);
  const VkBufferCopy region{srcOffset, info.offset + 4 * di::kSbtRegions, bytes};
  dev.vt.CmdCopyBuffer(cb, src, info.buffer, 1, &region);
  cmd.layerCommands += 2;
  return true;
}

// After an Indirect2 trace: the shaders' write of di::kBeyondSelector before the host's read once the command
// buffer is done (a fence makes no device write visible to the host by itself).
void beyondSelectorToHost(DeviceData& dev, VkCommandBuffer cb, CmdState& cmd) {
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  dev.vt.CmdPipelineBarrier(cb, VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0,
                            nullptr, 0, nullptr);
  ++cmd.layerCommands;
}

// A set of the layer's set layout from the command buffer's pools (a new pool when they are full).
VkDescriptorSet dispatchSet(DeviceData& dev, CmdState& cmd) {
  if (cmd.dispatchSetsUsed == CmdState::kDispatchSetsPerPool && cmd.dispatchPool + 1 < cmd.dispatchPools.size()) {
    ++cmd.dispatchPool;
    cmd.dispatchSetsUsed = 0;
  }
  if (cmd.dispatchPools.empty() || cmd.dispatchSetsUsed == CmdState::kDispatchSetsPerPool) {
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, CmdState::kDispatchSetsPerPool};
    VkDescriptorPoolCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    ci.maxSets = CmdState::kDispatchSetsPerPool;
    ci.poolSizeCount = 1;
    ci.pPoolSizes = &size;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    if (dev.vt.CreateDescriptorPool(dev.device, &ci, nullptr, &pool) != VK_SUCCESS) return VK_NULL_HANDLE;
    cmd.dispatchPools.push_back(pool);
    cmd.dispatchPool = uint32_t(cmd.dispatchPools.size() - 1);
    cmd.dispatchSetsUsed = 0;
  }
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  ai.descriptorPool = cmd.dispatchPools[cmd.dispatchPool];
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &dev.dispatchSetLayout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  if (dev.vt.AllocateDescriptorSets(dev.device, &ai, &set) != VK_SUCCESS) return VK_NULL_HANDLE;
  ++cmd.dispatchSetsUsed;
  return set;
}

// Where a trace's miss and hit regions are: given at the record (miss, hit), or in an Indirect2 command on the
// device (indirect2, its address).
struct Regions {
  const VkStridedDeviceAddressRegionKHR* miss = nullptr;
  const VkStridedDeviceAddressRegionKHR* hit = nullptr;
  VkDeviceAddress indirect2 = 0;
};

void putRegion(uint32_t* w, const VkStridedDeviceAddressRegionKHR& r) {
  putAddress(w, r.deviceAddress);
  putAddress(w + 2, r.size);
  putAddress(w + 4, r.stride);
}

// Records in a hit region: every index whose record starts inside it (index * stride < size); stride 0 puts
// them all at the base, which one selector record reaches.
uint32_t hitRecordsOf(const VkStridedDeviceAddressRegionKHR& hit) {
  if (!hit.stride) return hit.size ? 1 : 0;
  return static_cast<uint32_t>(std::min<VkDeviceSize>((hit.size + hit.stride - 1) / hit.stride, UINT32_MAX));
}

// `slots`: the launch's invocations, or DispatchRecord::kIndirect.
bool prepareDispatch(DeviceData& dev, VkCommandBuffer cb, CmdState& cmd, const PipelineInfo& pi, const Regions& regions,
                     uint64_t slots) {
  if (slots != DispatchRecord::kIndirect && slots > dev.launchLimit) {
    cmd.fail("a trace of " + std::to_string(slots) + " rays is more than the emulation's launch limit " +
             std::to_string(dev.launchLimit) + " (maxRayDispatchInvocationCount)");
    return false;
  }
  DispatchRecord rec;
  rec.slots = static_cast<uint32_t>(slots);
  rec.slotWords = pi.slotWords;
  rec.descriptorEntries = pi.descriptorEntries;
  rec.asBindings = pi.asBindings;
  rec.needsTlasList = pi.needsTlasList;
  rec.needsSelector = pi.needsSelector;
  // Room for a few TLASes created between this recording and the submit; the submit moves the table when
  // more were (submit.cpp).
  rec.capacityEntries = pi.descriptorEntries + (pi.needsTlasList ? liveTlasCount(dev) + 16 : 0);
  rec.indirect2 = regions.indirect2 != 0;
  // An Indirect2 trace's hit region is on the device: the selector covers the setting's count (an execute beyond
  // it is reported, reportBeyondSelector).
  rec.hitRecords = rec.indirect2 ? dev.indirectHitRecords : hitRecordsOf(*regions.hit);
  rec.sets = cmd.rtSets;
  rec.pushed = cmd.rtPushed;
  rec.tlas = cmd.tlas;
  // A TLAS the layer has no instance copy of, bound now where the trace reads it: refused here already (the
  // submit checks again with what is bound and built then, and the TLAS list).
  for (const PipelineInfo::AsBinding& b : pi.asBindings) {
    const SetContents* set = nullptr;
    if (auto p = rec.pushed.find(b.set); p != rec.pushed.end()) set = p->second.get();
    else if (b.set < rec.sets.size())
      if (auto it = dev.sets.find(rec.sets[b.set]); it != dev.sets.end()) set = it->second.get();
    for (uint32_t k = 0; set && k < b.count; ++k) {
      const VkAccelerationStructureKHR as = set->get(b.binding, k);
      auto own = rec.tlas.find(as);
      auto a = dev.accels.find(as);
      const std::string& why = own != rec.tlas.end() ? own->second.refused
                               : a != dev.accels.end() ? a->second.submitted.refused : std::string();
      if (!why.empty()) {
        cmd.fail("a trace of an SER pipeline reads a TLAS the emulation has no instance copy of: " + why);
        return false;
      }
    }
  }

  Slice info, entries;
  const VkDeviceSize infoBytes = di::kHeaderWords * 4;
  const VkDeviceSize entryBytes = std::max<VkDeviceSize>(di::kEntryWords * 4 * VkDeviceSize(rec.capacityEntries), 16);
  if (!cmd.hostArena.alloc(dev, infoBytes, 16, info) || !cmd.hostArena.alloc(dev, entryBytes, 16, entries)) {
    cmd.fail("allocating the dispatch's emulation memory failed");
    return false;
  }
  auto* words = static_cast<uint32_t*>(info.mapped);
  std::memset(words, 0, infoBytes);
  std::memset(entries.mapped, 0, entryBytes);
  // Words 0-3 (the side buffer, its capacity, the slot words) are the queue's, written at submit.
  words[di::kHandleSize] = dev.rtProps.shaderGroupHandleSize;
  if (!rec.indirect2) {
    putRegion(words + di::kMissBase, *regions.miss);
    putRegion(words + di::kHitBase, *regions.hit);
  } else if (!copyRegions(dev, cb, cmd, regions.indirect2, info)) {
    return false;
  }
  putAddress(words + di::kEntryTable, entries.address);
  rec.info = words;
  rec.entries = static_cast<uint32_t*>(entries.mapped);

  // The layer's set: a uniform buffer of the DispatchInfo address, bound at the pipeline's dispatchSet with its
  // twin layout (compatible for every set of the application's: its bindings stay).
  Slice address;
  const VkDeviceSize align = std::max<VkDeviceSize>(dev.props.limits.minUniformBufferOffsetAlignment, 16);
  VkDescriptorSet set = VK_NULL_HANDLE;
  if (!cmd.hostArena.alloc(dev, 16, align, address) || !(set = dispatchSet(dev, cmd))) {
    cmd.fail("allocating the dispatch's emulation memory failed");
    return false;
  }
  putAddress(static_cast<uint32_t*>(address.mapped), info.address);
  VkDescriptorBufferInfo bi{address.buffer, address.offset, 8};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstSet = set;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  w.pBufferInfo = &bi;
  dev.vt.UpdateDescriptorSets(dev.device, 1, &w, 0, nullptr);
  orderAfterEarlierTraces(dev, cb, rec.indirect2);
  dev.vt.CmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, pi.twin->handle, pi.dispatchSet, 1, &set,
                               0, nullptr);
  cmd.layerCommands += 2;
  if (rec.needsSelector) dev.selector.wanted = std::max(dev.selector.wanted, selectorRecordsFor(rec.hitRecords));
  cmd.dispatches.push_back(std::move(rec));
  return true;
}

// The application sized a dynamic stack for its own depth; the raised depth needs more (pipelines.cpp).
void raiseStackSize(DeviceData& dev, VkCommandBuffer cb, CmdState& cmd, const PipelineInfo& pi) {
  if (!pi.dynamicStack || !pi.extraStack || !cmd.appStackSize) return;
  const uint32_t size = static_cast<uint32_t>(std::min<VkDeviceSize>(cmd.appStackSize + pi.extraStack, UINT32_MAX));
  if (cmd.stackSize != size) {
    dev.vt.CmdSetRayTracingPipelineStackSizeKHR(cb, size);
    ++cmd.layerCommands;
  }
  cmd.stackSize = size;
}

const PipelineInfo* lowered(DeviceData& dev, CmdState* cmd) {
  if (!cmd) return nullptr;
  auto it = dev.pipelines.find(cmd->rtPipeline);
  return it == dev.pipelines.end() ? nullptr : &it->second;
}

}  // namespace

VKAPI_ATTR void VKAPI_CALL CmdTraceRaysKHR(VkCommandBuffer cb, const VkStridedDeviceAddressRegionKHR* raygen,
                                           const VkStridedDeviceAddressRegionKHR* miss,
                                           const VkStridedDeviceAddressRegionKHR* hit,
                                           const VkStridedDeviceAddressRegionKHR* callable, uint32_t w, uint32_t h,
                                           uint32_t d) {
  DeviceData* dev = deviceOf(cb);
  {
    std::lock_guard lock(dev->mu);
    CmdState* cmd = dev->cmd(cb);
    if (const PipelineInfo* pi = lowered(*dev, cmd)) {
      raiseStackSize(*dev, cb, *cmd, *pi);
      // A refused trace is not recorded (the command buffer fails vkEndCommandBuffer): without the layer's set
      // bound it would be invalid for the layers below.
      if (!prepareDispatch(*dev, cb, *cmd, *pi, {miss, hit}, uint64_t(w) * h * d)) return;
      if (statsEnabled()) ++stats().dispatches;
    }
  }
  dev->vt.CmdTraceRaysKHR(cb, raygen, miss, hit, callable, w, h, d);
}

VKAPI_ATTR void VKAPI_CALL CmdTraceRaysIndirectKHR(VkCommandBuffer cb, const VkStridedDeviceAddressRegionKHR* raygen,
                                                   const VkStridedDeviceAddressRegionKHR* miss,
                                                   const VkStridedDeviceAddressRegionKHR* hit,
                                                   const VkStridedDeviceAddressRegionKHR* callable,
                                                   VkDeviceAddress indirect) {
  DeviceData* dev = deviceOf(cb);
  {
    std::lock_guard lock(dev->mu);
    CmdState* cmd = dev->cmd(cb);
    // The launch size is on the device: the queue's side buffer holds the launch limit's slots.
    if (const PipelineInfo* pi = lowered(*dev, cmd)) {
      raiseStackSize(*dev, cb, *cmd, *pi);
      if (!prepareDispatch(*dev, cb, *cmd, *pi, {miss, hit}, DispatchRecord::kIndirect)) return;
      if (statsEnabled()) ++stats().dispatches;
    }
  }
  dev->vt.CmdTraceRaysIndirectKHR(cb, raygen, miss, hit, callable, indirect);
}

VKAPI_ATTR void VKAPI_CALL CmdTraceRaysIndirect2KHR(VkCommandBuffer cb, VkDeviceAddress indirect) {
  DeviceData* dev = deviceOf(cb);
  bool lowers = false;
  {
    std::lock_guard lock(dev->mu);
    CmdState* cmd = dev->cmd(cb);
    // The launch size and the shader binding table are on the device: the side buffer holds the launch limit's
    // slots, and the SBT regions the shaders read are copied from the command (copyRegions).
    if (const PipelineInfo* pi = lowered(*dev, cmd)) {
      raiseStackSize(*dev, cb, *cmd, *pi);
      if (!prepareDispatch(*dev, cb, *cmd, *pi, {nullptr, nullptr, indirect}, DispatchRecord::kIndirect)) return;
      if (statsEnabled()) ++stats().dispatches;
      lowers = true;
    }
  }
  dev->vt.CmdTraceRaysIndirect2KHR(cb, indirect);
  if (lowers) {
    std::lock_guard lock(dev->mu);
    if (CmdState* cmd = dev->cmd(cb)) beyondSelectorToHost(*dev, cb, *cmd);
  }
}

void reportBeyondSelector(const DeviceData& dev, const CmdState& cmd) {
  for (const DispatchRecord& rec : cmd.dispatches) {
    if (!rec.indirect2 || !rec.info[di::kBeyondSelector]) continue;
    const uint32_t index = rec.info[di::kBeyondSelector] - 1;
    layerMessage(dev.instance,
                 "a vkCmdTraceRaysIndirect2KHR trace of an SER pipeline executed hit record " + std::to_string(index) +
                     ", inside its hit region but beyond the " + std::to_string(rec.info[di::kSelectorRecords]) +
                     " records the emulation's selector reaches: that execute ran nothing. An Indirect2 trace's hit "
                     "region is known only on the device; the selector covers the setting indirect_hit_records (now " +
                     std::to_string(dev.indirectHitRecords) + "): raise it above " + std::to_string(index) +
                     " (VK_SER_EMULATION_INDIRECT_HIT_RECORDS, ser_emulation.indirect_hit_records or "
                     "VkLayerSettingsCreateInfoEXT)");
  }
}

}  // namespace serlayer::rt
