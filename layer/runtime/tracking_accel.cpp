// Acceleration structures: addresses, and the layer's copy of each TLAS's instances (the shaders read the
// instance SBT offset and transforms from it; the application may free its instance buffer after the
// build, so the copy is taken when the build executes, in the application's command buffer).
#include <cstring>

#include "runtime/intercepts.h"
#include "runtime/state.h"

namespace serlayer::rt {

namespace {

// Makes sure the TLAS's copy can hold count instances, in host-visible memory for host builds.
LayerBuffer* ensureCopy(DeviceData& dev, AccelInfo& a, uint32_t count, bool host) {
  const VkDeviceSize need = std::max<VkDeviceSize>(count, 1) * kInstanceBytes;
  if (a.instances && a.instances->size >= need && (!host || a.instances->mapped)) return a.instances.get();
  if (a.instances) a.retired.push_back(a.instances);  // a pending command may still read it
  auto b = std::make_shared<LayerBuffer>();
  VkDeviceSize size = std::max<VkDeviceSize>(need, 64 * kInstanceBytes);
  if (!createLayerBuffer(dev, size, kLayerBufferUsage, host, *b)) return nullptr;
  a.instances = b;
  return b.get();
}

const VkAccelerationStructureGeometryKHR& geometry(const VkAccelerationStructureBuildGeometryInfoKHR& info) {
  return info.pGeometries ? info.pGeometries[0] : *info.ppGeometries[0];
}

// Before: everything earlier (writes of the instance data, earlier traces reading the old copy) against
// the copy. After: the copy against the ray tracing shaders that read it.
void copyBarrier(DeviceData& dev, VkCommandBuffer cb, bool before) {
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = before ? VK_ACCESS_MEMORY_WRITE_BIT : VK_ACCESS_TRANSFER_WRITE_BIT;
  mb.dstAccessMask = before ? VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT : VK_ACCESS_SHADER_READ_BIT;
  dev.vt.CmdPipelineBarrier(cb, before ? VK_PIPELINE_STAGE_ALL_COMMANDS_BIT : VK_PIPELINE_STAGE_TRANSFER_BIT,
                            before ? VK_PIPELINE_STAGE_TRANSFER_BIT : VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR,
                            0, 1, &mb, 0, nullptr, 0, nullptr);
}

struct PendingCopy { VkBuffer src; VkBuffer dst; VkBufferCopy region; };

void emitCopies(DeviceData& dev, VkCommandBuffer cb, CmdState& cmd, const std::vector<PendingCopy>& copies) {
  if (copies.empty()) return;
  cmd.layerCommands += uint32_t(copies.size()) + 2;
  copyBarrier(dev, cb, true);
  for (const PendingCopy& c : copies) dev.vt.CmdCopyBuffer(cb, c.src, c.dst, 1, &c.region);
  copyBarrier(dev, cb, false);
}

}  // namespace

VKAPI_ATTR VkResult VKAPI_CALL CreateAccelerationStructureKHR(VkDevice device,
                                                              const VkAccelerationStructureCreateInfoKHR* ci,
                                                              const VkAllocationCallbacks* alloc,
                                                              VkAccelerationStructureKHR* out) {
  DeviceData* dev = deviceOf(device);
  VkResult r = dev->vt.CreateAccelerationStructureKHR(device, ci, alloc, out);
  if (r != VK_SUCCESS) return r;
  AccelInfo info;
  info.type = ci->type;
  VkAccelerationStructureDeviceAddressInfoKHR ai{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR};
  ai.accelerationStructure = *out;
  // VUID-vkCreateAccelerationStructureKHR-buffer-03614 has the buffer bound already, so the address exists.
  info.address = dev->vt.GetAccelerationStructureDeviceAddressKHR(device, &ai);
  std::lock_guard lock(dev->mu);
  dev->accels[*out] = std::move(info);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL DestroyAccelerationStructureKHR(VkDevice device, VkAccelerationStructureKHR as,
                                                           const VkAllocationCallbacks* alloc) {
  DeviceData* dev = deviceOf(device);
  {
    std::lock_guard lock(dev->mu);
    auto it = dev->accels.find(as);
    if (it != dev->accels.end()) {
      // The application guarantees no pending use of the AS, and so of its copies.
      if (it->second.instances) destroyLayerBuffer(*dev, *it->second.instances);
      for (auto& b : it->second.retired) destroyLayerBuffer(*dev, *b);
      dev->accels.erase(it);
    }
  }
  dev->vt.DestroyAccelerationStructureKHR(device, as, alloc);
}

VKAPI_ATTR void VKAPI_CALL CmdBuildAccelerationStructuresKHR(
    VkCommandBuffer cb, uint32_t n, const VkAccelerationStructureBuildGeometryInfoKHR* infos,
    const VkAccelerationStructureBuildRangeInfoKHR* const* ranges) {
  DeviceData* dev = deviceOf(cb);
  {
    std::lock_guard lock(dev->mu);
    CmdState* cmd = dev->cmd(cb);
    std::vector<PendingCopy> copies;
    for (uint32_t i = 0; i < n && cmd; ++i) {
      const VkAccelerationStructureBuildGeometryInfoKHR& info = infos[i];
      if (info.type != VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR) continue;
      AccelInfo& a = dev->accels[info.dstAccelerationStructure];
      a.type = VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR;
      // This recording's copy of the TLAS from here on. The count is claimed only once the copy is queued: a
      // failed build must not leave a count the copy does not hold (the shaders bound their instance reads by it).
      TlasCopy& recorded = cmd->tlas[info.dstAccelerationStructure];
      recorded = {};
      if (info.geometryCount == 0) continue;
      const VkAccelerationStructureGeometryInstancesDataKHR& inst = geometry(info).geometry.instances;
      const uint32_t count = ranges[i][0].primitiveCount;
      if (count == 0) continue;
      if (inst.arrayOfPointers) {
        recorded.refused = "a top-level build with arrayOfPointers instance data is not supported with SER";
        continue;
      }
      const VkDeviceAddress src = inst.data.deviceAddress + ranges[i][0].primitiveOffset;
      const VkDeviceSize bytes = VkDeviceSize(count) * kInstanceBytes;
      VkBuffer srcBuffer;
      VkDeviceSize srcOffset;
      if (!dev->resolveAddress(src, bytes, srcBuffer, srcOffset, VK_BUFFER_USAGE_2_TRANSFER_SRC_BIT)) {
        recorded.refused = "top-level build instance data at " + hex(src) + " is not inside a buffer the layer tracks";
        continue;
      }
      LayerBuffer* dst = ensureCopy(*dev, a, count, false);
      if (!dst) { cmd->fail("allocating the instance copy failed"); continue; }
      copies.push_back({srcBuffer, dst->buffer, {srcOffset, 0, bytes}});
      recorded = {a.instances, count};
    }
    if (cmd) emitCopies(*dev, cb, *cmd, copies);
  }
  dev->vt.CmdBuildAccelerationStructuresKHR(cb, n, infos, ranges);
}

VKAPI_ATTR void VKAPI_CALL CmdBuildAccelerationStructuresIndirectKHR(
    VkCommandBuffer cb, uint32_t n, const VkAccelerationStructureBuildGeometryInfoKHR* infos,
    const VkDeviceAddress* addrs, const uint32_t* strides, const uint32_t* const* maxCounts) {
  DeviceData* dev = deviceOf(cb);
  {
    std::lock_guard lock(dev->mu);
    CmdState* cmd = dev->cmd(cb);
    for (uint32_t i = 0; i < n && cmd; ++i)
      if (infos[i].type == VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR) {
        dev->accels[infos[i].dstAccelerationStructure].type = VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR;
        cmd->tlas[infos[i].dstAccelerationStructure] = {
            nullptr, 0, "an indirect top-level build is not supported with SER (the instance count is on the device)"};
      }
  }
  dev->vt.CmdBuildAccelerationStructuresIndirectKHR(cb, n, infos, addrs, strides, maxCounts);
}

VKAPI_ATTR void VKAPI_CALL CmdCopyMemoryToAccelerationStructureKHR(VkCommandBuffer cb,
                                                                   const VkCopyMemoryToAccelerationStructureInfoKHR* info) {
  DeviceData* dev = deviceOf(cb);
  {
    std::lock_guard lock(dev->mu);
    auto dst = dev->accels.find(info->dst);
    CmdState* cmd = dev->cmd(cb);
    // A deserialized TLAS's instances exist only inside the serialized blob: no copy can be taken.
    if (cmd && dst != dev->accels.end() && dst->second.type == VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR)
      cmd->tlas[info->dst] = {nullptr, 0,
                              "a deserialized top-level acceleration structure is not supported with SER (its instances "
                              "are unknown)"};
  }
  dev->vt.CmdCopyMemoryToAccelerationStructureKHR(cb, info);
}

// The host form: the TLAS as submitted has no copy from now on (a lowered trace that reads it fails the submit).
VKAPI_ATTR VkResult VKAPI_CALL CopyMemoryToAccelerationStructureKHR(VkDevice device, VkDeferredOperationKHR deferred,
                                                                    const VkCopyMemoryToAccelerationStructureInfoKHR* info) {
  DeviceData* dev = deviceOf(device);
  {
    std::lock_guard lock(dev->mu);
    auto dst = dev->accels.find(info->dst);
    if (dst != dev->accels.end() && dst->second.type == VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR)
      dst->second.submitted = {nullptr, 0,
                               "a deserialized top-level acceleration structure is not supported with SER (its "
                               "instances are unknown)"};
  }
  return dev->vt.CopyMemoryToAccelerationStructureKHR(device, deferred, info);
}

VKAPI_ATTR VkResult VKAPI_CALL BuildAccelerationStructuresKHR(
    VkDevice device, VkDeferredOperationKHR deferred, uint32_t n, const VkAccelerationStructureBuildGeometryInfoKHR* infos,
    const VkAccelerationStructureBuildRangeInfoKHR* const* ranges) {
  DeviceData* dev = deviceOf(device);
  {
    std::lock_guard lock(dev->mu);
    for (uint32_t i = 0; i < n; ++i) {
      const VkAccelerationStructureBuildGeometryInfoKHR& info = infos[i];
      if (info.type != VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR) continue;
      AccelInfo& a = dev->accels[info.dstAccelerationStructure];
      a.type = VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR;
      a.submitted = {};  // claimed once the copy holds the instances (as in the device build)
      if (info.geometryCount == 0) continue;
      const VkAccelerationStructureGeometryInstancesDataKHR& inst = geometry(info).geometry.instances;
      const uint32_t count = ranges[i][0].primitiveCount;
      if (count == 0) continue;
      LayerBuffer* dst = ensureCopy(*dev, a, count, true);
      if (!dst) { layerMessage(dev->instance, "allocating a host instance copy failed"); return VK_ERROR_OUT_OF_HOST_MEMORY; }
      a.submitted = {a.instances, count};
      const char* base = static_cast<const char*>(inst.data.hostAddress) + ranges[i][0].primitiveOffset;
      for (uint32_t k = 0; k < count; ++k) {
        const void* src = inst.arrayOfPointers ? reinterpret_cast<const void* const*>(base)[k] : base + k * kInstanceBytes;
        std::memcpy(static_cast<char*>(dst->mapped) + k * kInstanceBytes, src, kInstanceBytes);
      }
    }
  }
  return dev->vt.BuildAccelerationStructuresKHR(device, deferred, n, infos, ranges);
}

VKAPI_ATTR void VKAPI_CALL CmdCopyAccelerationStructureKHR(VkCommandBuffer cb,
                                                           const VkCopyAccelerationStructureInfoKHR* info) {
  DeviceData* dev = deviceOf(cb);
  {
    std::lock_guard lock(dev->mu);
    auto src = dev->accels.find(info->src);
    CmdState* cmd = dev->cmd(cb);
    if (cmd && src != dev->accels.end() && src->second.type == VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR) {
      // The source as this recording leaves it at this point: its own build, else the submitted one.
      auto own = cmd->tlas.find(info->src);
      const TlasCopy from = own != cmd->tlas.end() ? own->second : src->second.submitted;
      AccelInfo& d = dev->accels[info->dst];
      d.type = VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR;
      TlasCopy& recorded = cmd->tlas[info->dst];
      recorded = {};
      recorded.refused = from.refused;  // a copy of a TLAS the layer has no instances of has none either
      if (from.buffer && from.count) {
        LayerBuffer* dst = ensureCopy(*dev, d, from.count, false);
        if (!dst) cmd->fail("allocating the instance copy failed");
        else {
          emitCopies(*dev, cb, *cmd, {{from.buffer->buffer, dst->buffer, {0, 0, VkDeviceSize(from.count) * kInstanceBytes}}});
          recorded = {d.instances, from.count};
        }
      }
    }
  }
  dev->vt.CmdCopyAccelerationStructureKHR(cb, info);
}

VKAPI_ATTR VkResult VKAPI_CALL CopyAccelerationStructureKHR(VkDevice device, VkDeferredOperationKHR deferred,
                                                            const VkCopyAccelerationStructureInfoKHR* info) {
  DeviceData* dev = deviceOf(device);
  {
    std::lock_guard lock(dev->mu);
    auto src = dev->accels.find(info->src);
    if (src != dev->accels.end() && src->second.type == VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR) {
      const TlasCopy from = src->second.submitted;
      AccelInfo& d = dev->accels[info->dst];
      d.type = VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR;
      d.submitted = {};
      d.submitted.refused = from.refused;
      // A host copy follows host builds, whose copies are host-visible.
      if (from.buffer && from.buffer->mapped && from.count) {
        if (LayerBuffer* dst = ensureCopy(*dev, d, from.count, true)) {
          std::memcpy(dst->mapped, from.buffer->mapped, size_t(from.count) * kInstanceBytes);
          d.submitted = {d.instances, from.count};
        }
      }
    }
  }
  return dev->vt.CopyAccelerationStructureKHR(device, deferred, info);
}

}  // namespace serlayer::rt
