// Application buffers by device address, so instance data given as an address can be copied with
// vkCmdCopyBuffer (the layer must name a VkBuffer for that).
#include <vulkan/utility/vk_safe_struct.hpp>

#include "runtime/intercepts.h"
#include "runtime/pnext.h"
#include "runtime/state.h"

namespace serlayer::rt {

namespace {

VkDeviceAddress queryAddress(DeviceData& dev, VkBuffer buffer) {
  VkBufferDeviceAddressInfo ai{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO};
  ai.buffer = buffer;
  auto fn = dev.vt.GetBufferDeviceAddress ? dev.vt.GetBufferDeviceAddress : dev.vt.GetBufferDeviceAddressKHR;
  return fn(dev.device, &ai);
}

// Called with the device mutex held, after the buffer is bound: the address is known from then on.
void noteBound(DeviceData& dev, VkBuffer buffer) {
  auto it = dev.buffers.find(buffer);
  if (it == dev.buffers.end() || !(it->second.usage & VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT)) return;
  it->second.address = queryAddress(dev, buffer);
  if (it->second.address) dev.byAddress.emplace(it->second.address, buffer);
}

void forget(DeviceData& dev, VkBuffer buffer) {
  auto it = dev.buffers.find(buffer);
  if (it == dev.buffers.end()) return;
  for (auto [a, e] = dev.byAddress.equal_range(it->second.address); a != e; ++a)
    if (a->second == buffer) { dev.byAddress.erase(a); break; }
  dev.buffers.erase(it);
}

}  // namespace

bool DeviceData::resolveAddress(VkDeviceAddress address, VkDeviceSize size, VkBuffer& buffer, VkDeviceSize& offset,
                                VkBufferUsageFlags2 need) const {
  // Buffers may alias, so walk back from the last start at or below the address, bounded by the largest
  // buffer size seen.
  auto it = byAddress.upper_bound(address);
  while (it != byAddress.begin()) {
    --it;
    if (address - it->first > maxBufferSize) break;
    const BufferInfo& b = buffers.at(it->second);
    if (address + size <= it->first + b.size && (b.usage & need) == need) {
      buffer = it->second;
      offset = address - it->first;
      return true;
    }
  }
  return false;
}

VKAPI_ATTR VkResult VKAPI_CALL CreateBuffer(VkDevice device, const VkBufferCreateInfo* ci,
                                            const VkAllocationCallbacks* alloc, VkBuffer* out) {
  DeviceData* dev = deviceOf(device);
  BufferInfo info;
  info.size = ci->size;
  info.usage = ci->usage;
  // VkBufferUsageFlags2CreateInfo (maintenance5) replaces usage when present.
  auto* u2 = findInChain<VkBufferUsageFlags2CreateInfo>(ci->pNext, VK_STRUCTURE_TYPE_BUFFER_USAGE_FLAGS_2_CREATE_INFO);
  if (u2) info.usage = u2->usage;
  VkResult r;
  if (info.usage & (VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR |
                    VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT)) {
    // Instance data lives in such buffers (VUID-vkCmdBuildAccelerationStructuresKHR-geometry-03673), and
    // vkCmdTraceRaysIndirect2KHR commands (VUID-vkCmdTraceRaysIndirect2KHR-indirectDeviceAddress-03633); the layer
    // copies from them with vkCmdCopyBuffer, which needs TRANSFER_SRC (VUID-vkCmdCopyBuffer-srcBuffer-00118).
    info.usage |= VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    vku::safe_VkBufferCreateInfo copy(ci);
    copy.usage |= VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    if (u2)
      const_cast<VkBufferUsageFlags2CreateInfo*>(findInChain<VkBufferUsageFlags2CreateInfo>(
          copy.pNext, VK_STRUCTURE_TYPE_BUFFER_USAGE_FLAGS_2_CREATE_INFO))->usage |= VK_BUFFER_USAGE_2_TRANSFER_SRC_BIT;
    r = dev->vt.CreateBuffer(device, copy.ptr(), alloc, out);
  } else {
    r = dev->vt.CreateBuffer(device, ci, alloc, out);
  }
  if (r != VK_SUCCESS) return r;
  std::lock_guard lock(dev->mu);
  dev->buffers[*out] = info;
  dev->maxBufferSize = std::max(dev->maxBufferSize, ci->size);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL DestroyBuffer(VkDevice device, VkBuffer buffer, const VkAllocationCallbacks* alloc) {
  DeviceData* dev = deviceOf(device);
  {
    std::lock_guard lock(dev->mu);
    forget(*dev, buffer);
  }
  dev->vt.DestroyBuffer(device, buffer, alloc);
}

VKAPI_ATTR VkResult VKAPI_CALL BindBufferMemory(VkDevice device, VkBuffer buffer, VkDeviceMemory memory,
                                                VkDeviceSize offset) {
  DeviceData* dev = deviceOf(device);
  VkResult r = dev->vt.BindBufferMemory(device, buffer, memory, offset);
  if (r != VK_SUCCESS) return r;
  std::lock_guard lock(dev->mu);
  noteBound(*dev, buffer);
  return r;
}

static VkResult bind2(VkDevice device, uint32_t n, const VkBindBufferMemoryInfo* infos, bool khr) {
  DeviceData* dev = deviceOf(device);
  VkResult r = (khr ? dev->vt.BindBufferMemory2KHR : dev->vt.BindBufferMemory2)(device, n, infos);
  std::lock_guard lock(dev->mu);
  for (uint32_t i = 0; i < n; ++i) {
    // With maintenance6 each bind reports its own result; without it any failure fails them all.
    auto* status = findInChain<VkBindMemoryStatus>(infos[i].pNext, VK_STRUCTURE_TYPE_BIND_MEMORY_STATUS);
    if (status ? *status->pResult == VK_SUCCESS : r == VK_SUCCESS) noteBound(*dev, infos[i].buffer);
  }
  return r;
}

VKAPI_ATTR VkResult VKAPI_CALL BindBufferMemory2(VkDevice device, uint32_t n, const VkBindBufferMemoryInfo* infos) {
  return bind2(device, n, infos, false);
}
VKAPI_ATTR VkResult VKAPI_CALL BindBufferMemory2KHR(VkDevice device, uint32_t n,
                                                    const VkBindBufferMemoryInfo* infos) {
  return bind2(device, n, infos, true);
}

// Bound buffers with the address usage have their entry already; a sparse buffer (bound through
// vkQueueBindSparse, not tracked) gets it when the application asks for its address.
static VkDeviceAddress address(VkDevice device, const VkBufferDeviceAddressInfo* info) {
  DeviceData* dev = deviceOf(device);
  VkDeviceAddress a = queryAddress(*dev, info->buffer);
  std::lock_guard lock(dev->mu);
  auto it = dev->buffers.find(info->buffer);
  if (it != dev->buffers.end() && !it->second.address && a) {
    it->second.address = a;
    dev->byAddress.emplace(a, info->buffer);
  }
  return a;
}

VKAPI_ATTR VkDeviceAddress VKAPI_CALL GetBufferDeviceAddress(VkDevice d, const VkBufferDeviceAddressInfo* i) {
  return address(d, i);
}
VKAPI_ATTR VkDeviceAddress VKAPI_CALL GetBufferDeviceAddressKHR(VkDevice d, const VkBufferDeviceAddressInfo* i) {
  return address(d, i);
}
VKAPI_ATTR VkDeviceAddress VKAPI_CALL GetBufferDeviceAddressEXT(VkDevice d, const VkBufferDeviceAddressInfo* i) {
  return address(d, i);
}

}  // namespace serlayer::rt
