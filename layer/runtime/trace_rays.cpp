// vkCmdTraceRaysKHR of a lowered pipeline: a DispatchInfo block, its AS entry table and a side buffer for
// this dispatch, the mode array zeroed, the DispatchInfo address pushed at pushOffset; the AS entries, the
// selector and the TLAS list are written at submit (submit.cpp).
#include <cstring>

#include "runtime/intercepts.h"
#include "runtime/state.h"
#include "runtime/stats.h"

namespace serlayer::rt {

uint32_t selectorRecordsFor(uint32_t hitRecords);  // selector.cpp
uint32_t liveTlasCount(const DeviceData& dev);     // submit.cpp

namespace {

// The slots' first access is by the ray tracing shaders after the fill; an earlier dispatch that used the
// same memory (a resubmission of this command buffer) is ordered before the fill.
void fillBarriers(DeviceData& dev, VkCommandBuffer cb, bool before) {
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = before ? VK_ACCESS_SHADER_WRITE_BIT : VK_ACCESS_TRANSFER_WRITE_BIT;
  mb.dstAccessMask = before ? VK_ACCESS_TRANSFER_WRITE_BIT : VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
  const VkPipelineStageFlags rt = VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR, tr = VK_PIPELINE_STAGE_TRANSFER_BIT;
  dev.vt.CmdPipelineBarrier(cb, before ? rt : tr, before ? tr : rt, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

bool prepareDispatch(DeviceData& dev, VkCommandBuffer cb, CmdState& cmd, const PipelineInfo& pi,
                     const VkStridedDeviceAddressRegionKHR& miss, const VkStridedDeviceAddressRegionKHR& hit,
                     uint32_t w, uint32_t h, uint32_t d) {
  const uint64_t slots64 = uint64_t(w) * h * d;
  if (slots64 > kMaxSlots) {
    cmd.fail("a trace of " + std::to_string(slots64) + " rays is too large for the emulation's side buffer");
    return false;
  }
  const uint32_t slots = static_cast<uint32_t>(slots64);
  DispatchRecord rec;
  rec.descriptorEntries = pi.descriptorEntries;
  rec.asBindings = pi.asBindings;
  rec.needsTlasList = pi.needsTlasList;
  rec.needsSelector = pi.needsSelector;
  // Room for a few TLASes created between this recording and the submit; the submit moves the table when
  // more were (submit.cpp).
  rec.capacityEntries = pi.descriptorEntries + (pi.needsTlasList ? liveTlasCount(dev) + 16 : 0);
  rec.hitRecords = hit.stride ? static_cast<uint32_t>(hit.size / hit.stride) : (hit.size ? 1 : 0);
  rec.sets = cmd.rtSets;
  rec.pushed = cmd.rtPushed;

  Slice info, entries, side;
  const VkDeviceSize infoBytes = kDispatchHeaderWords * 4;
  const VkDeviceSize entryBytes = std::max<VkDeviceSize>(kAsEntryWords * 4 * VkDeviceSize(rec.capacityEntries), 16);
  const VkDeviceSize modeBytes = (VkDeviceSize(slots) * 4 + 15) / 16 * 16;
  const VkDeviceSize sideBytes = modeBytes + VkDeviceSize(slots) * kSlotWords * 4;
  if (!cmd.hostArena.alloc(dev, infoBytes, 16, info) || !cmd.hostArena.alloc(dev, entryBytes, 16, entries) ||
      !cmd.deviceArena.alloc(dev, std::max<VkDeviceSize>(sideBytes, 16), 256, side)) {
    cmd.fail("allocating the dispatch's emulation memory failed");
    return false;
  }
  auto* words = static_cast<uint32_t*>(info.mapped);
  std::memset(words, 0, infoBytes);
  std::memset(entries.mapped, 0, entryBytes);
  putAddress(words + 0, side.address);
  words[2] = slots;
  words[3] = kSlotWords;
  words[7] = dev.rtProps.shaderGroupHandleSize;
  putAddress(words + 8, hit.deviceAddress);
  words[10] = static_cast<uint32_t>(hit.stride);
  putAddress(words + 12, miss.deviceAddress);
  words[14] = static_cast<uint32_t>(miss.stride);
  putAddress(words + kEntryTableWord, entries.address);
  rec.info = words;
  rec.entries = static_cast<uint32_t*>(entries.mapped);

  if (slots) {
    fillBarriers(dev, cb, true);
    dev.vt.CmdFillBuffer(cb, side.buffer, side.offset, VkDeviceSize(slots) * 4, 0);  // every mode NONE
    fillBarriers(dev, cb, false);
  }
  uint32_t addr[2];
  putAddress(addr, info.address);
  // VUID-vkCmdPushConstants-offset-01795: every stage whose range holds these bytes.
  dev.vt.CmdPushConstants(cb, pi.pushLayout, pi.pushStages, dev.pushOffset, 8, addr);
  if (rec.needsSelector) dev.selector.wanted = std::max(dev.selector.wanted, selectorRecordsFor(rec.hitRecords));
  cmd.dispatches.push_back(std::move(rec));
  return true;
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
      prepareDispatch(*dev, cb, *cmd, *pi, *miss, *hit, w, h, d);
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
    // The launch size is on the device, so the side buffer cannot be sized.
    if (lowered(*dev, cmd)) cmd->fail("vkCmdTraceRaysIndirectKHR with an SER pipeline is not supported");
  }
  dev->vt.CmdTraceRaysIndirectKHR(cb, raygen, miss, hit, callable, indirect);
}

VKAPI_ATTR void VKAPI_CALL CmdTraceRaysIndirect2KHR(VkCommandBuffer cb, VkDeviceAddress indirect) {
  DeviceData* dev = deviceOf(cb);
  {
    std::lock_guard lock(dev->mu);
    CmdState* cmd = dev->cmd(cb);
    if (lowered(*dev, cmd)) cmd->fail("vkCmdTraceRaysIndirect2KHR with an SER pipeline is not supported");
  }
  dev->vt.CmdTraceRaysIndirect2KHR(cb, indirect);
}

}  // namespace serlayer::rt
