// vkCreateDevice: the SER extensions and feature structs never reach the driver; bufferDeviceAddress is
// enabled for the layer's own buffers; the properties the layer needs are recorded.
#include <algorithm>
#include <cstring>

#include <vulkan/utility/vk_safe_struct.hpp>

#include "runtime/intercepts.h"
#include "runtime/pnext.h"
#include "runtime/state.h"

namespace serlayer::rt {

bool isSerExtensionName(const char* name);  // physical_device.cpp
void destroyDeviceState(DeviceData& dev);    // teardown.cpp

namespace {

VkLayerDeviceCreateInfo* chainInfo(const VkDeviceCreateInfo* ci, VkLayerFunction fn) {
  auto* p = static_cast<VkLayerDeviceCreateInfo*>(const_cast<void*>(ci->pNext));
  for (; p; p = static_cast<VkLayerDeviceCreateInfo*>(const_cast<void*>(p->pNext)))
    if (p->sType == VK_STRUCTURE_TYPE_LOADER_DEVICE_CREATE_INFO && p->function == fn) return p;
  return nullptr;
}

bool hasExtension(const VkDeviceCreateInfo* ci, const char* name) {
  for (uint32_t i = 0; i < ci->enabledExtensionCount; ++i)
    if (std::strcmp(ci->ppEnabledExtensionNames[i], name) == 0) return true;
  return false;
}

bool nativeHas(InstanceData& inst, VkPhysicalDevice pd, const char* name) {
  uint32_t n = 0;
  inst.vt.EnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> v(n);
  inst.vt.EnumerateDeviceExtensionProperties(pd, nullptr, &n, v.data());
  for (uint32_t i = 0; i < n; ++i)
    if (std::strcmp(v[i].extensionName, name) == 0) return true;
  return false;
}

void recordProperties(DeviceData& dev) {
  InstanceData& inst = *dev.instance;
  dev.rtProps = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_PROPERTIES_KHR};
  dev.asProps = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_PROPERTIES_KHR, &dev.rtProps};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &dev.asProps};
  auto props2 = inst.vt.GetPhysicalDeviceProperties2 ? inst.vt.GetPhysicalDeviceProperties2
                                                     : inst.vt.GetPhysicalDeviceProperties2KHR;
  props2(dev.physicalDevice, &p2);
  dev.props = p2.properties;
  dev.rtProps.pNext = nullptr;
  dev.asProps.pNext = nullptr;
  // What the layer reports as maxRayDispatchInvocationCount (physical_device.cpp): an indirect trace's slots.
  dev.launchLimit = std::min(dev.rtProps.maxRayDispatchInvocationCount, emulatedLaunchLimit(dev.physicalDevice, props2));
  inst.vt.GetPhysicalDeviceMemoryProperties(dev.physicalDevice, &dev.memProps);
}

// The layer's set: one uniform buffer, the DispatchInfo address (DESIGN.md "What the shaders read").
VkResult createDispatchSetLayout(DeviceData& dev) {
  VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, kRtStages, nullptr};
  VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  ci.bindingCount = 1;
  ci.pBindings = &b;
  return dev.vt.CreateDescriptorSetLayout(dev.device, &ci, nullptr, &dev.dispatchSetLayout);
}

}  // namespace

VKAPI_ATTR VkResult VKAPI_CALL CreateDevice(VkPhysicalDevice pd, const VkDeviceCreateInfo* ci,
                                            const VkAllocationCallbacks* alloc, VkDevice* out) {
  InstanceData* inst = instanceOf(pd);
  VkLayerDeviceCreateInfo* link = chainInfo(ci, VK_LAYER_LINK_INFO);
  VkLayerDeviceCreateInfo* loaderData = chainInfo(ci, VK_LOADER_DATA_CALLBACK);
  if (!inst || !link || !link->u.pLayerInfo) return VK_ERROR_INITIALIZATION_FAILED;
  PFN_vkGetInstanceProcAddr nextGipa = link->u.pLayerInfo->pfnNextGetInstanceProcAddr;
  PFN_vkGetDeviceProcAddr nextGdpa = link->u.pLayerInfo->pfnNextGetDeviceProcAddr;
  auto nextCreate = reinterpret_cast<PFN_vkCreateDevice>(nextGipa(inst->instance, "vkCreateDevice"));
  if (!nextCreate) return VK_ERROR_INITIALIZATION_FAILED;

  const bool emulated = physicalDeviceEmulates(*inst, pd);
  const bool wantsSer = hasExtension(ci, VK_EXT_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME) ||
                        hasExtension(ci, VK_NV_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME);
  // SER where the layer cannot emulate it (no ray tracing pipeline) and the driver lacks it: the loader
  // let the names through because this layer's manifest lists them.
  if (wantsSer && !emulated) {
    for (const char* n : {VK_EXT_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME,
                          VK_NV_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME})
      if (hasExtension(ci, n) && !nativeHas(*inst, pd, n)) return VK_ERROR_EXTENSION_NOT_PRESENT;
  }

  link->u.pLayerInfo = link->u.pLayerInfo->pNext;  // the next layer finds its own link
  auto dev = std::make_unique<DeviceData>();
  dev->instance = inst;
  dev->physicalDevice = pd;
  dev->setLoaderData = loaderData ? loaderData->u.pfnSetDeviceLoaderData : nullptr;
  dev->emulate = emulated && wantsSer;
  dev->fastPath = inst->settings.fastPath;
  dev->indirectHitRecords = inst->settings.indirectHitRecords;

  VkResult r;
  if (!dev->emulate) {
    r = nextCreate(pd, ci, alloc, out);
  } else {
    // Deep copy (the loader's chain info structs are copied with it, already advanced).
    vku::safe_VkDeviceCreateInfo copy(ci);
    vku::RemoveExtension(copy, VK_EXT_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME);
    vku::RemoveExtension(copy, VK_NV_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME);
    while (vku::RemoveFromPnext(copy, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_INVOCATION_REORDER_FEATURES_EXT)) {}
    while (vku::RemoveFromPnext(copy, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_INVOCATION_REORDER_FEATURES_NV)) {}
    // The layer's buffers need device addresses. Only one of the two structs may carry the feature
    // (VUID-VkDeviceCreateInfo-pNext-02830), so set the one present or add the standalone struct.
    auto* v12 = const_cast<VkPhysicalDeviceVulkan12Features*>(findInChain<VkPhysicalDeviceVulkan12Features>(
        copy.pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES));
    auto* bda = const_cast<VkPhysicalDeviceBufferDeviceAddressFeatures*>(
        findInChain<VkPhysicalDeviceBufferDeviceAddressFeatures>(
            copy.pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_BUFFER_DEVICE_ADDRESS_FEATURES));
    if (v12) v12->bufferDeviceAddress = VK_TRUE;
    else if (bda) bda->bufferDeviceAddress = VK_TRUE;
    else {
      VkPhysicalDeviceBufferDeviceAddressFeatures add{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_BUFFER_DEVICE_ADDRESS_FEATURES};
      add.bufferDeviceAddress = VK_TRUE;
      vku::AddToPnext(copy, add);
    }
    r = nextCreate(pd, copy.ptr(), alloc, out);
  }
  if (r != VK_SUCCESS) return r;

  dev->device = *out;
  vkuInitDeviceDispatchTable(*out, &dev->vt, nextGdpa);
  recordProperties(*dev);
  if (dev->emulate && createDispatchSetLayout(*dev) != VK_SUCCESS) {
    dev->vt.DestroyDevice(*out, alloc);
    *out = VK_NULL_HANDLE;
    return VK_ERROR_INITIALIZATION_FAILED;
  }
  dev->rayQuery = hasExtension(ci, VK_KHR_RAY_QUERY_EXTENSION_NAME);
  if (auto* group = findInChain<VkDeviceGroupDeviceCreateInfo>(ci->pNext, VK_STRUCTURE_TYPE_DEVICE_GROUP_DEVICE_CREATE_INFO))
    dev->groupDevices = std::max(group->physicalDeviceCount, 1u);
  dev->positionFetch =
      hasExtension(ci, VK_KHR_RAY_TRACING_POSITION_FETCH_EXTENSION_NAME) &&
      [&] {
        auto* f = findInChain<VkPhysicalDeviceRayTracingPositionFetchFeaturesKHR>(
            ci->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_POSITION_FETCH_FEATURES_KHR);
        return f && f->rayTracingPositionFetch;
      }();
  registerDevice(*out, std::move(dev));
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL DestroyDevice(VkDevice device, const VkAllocationCallbacks* alloc) {
  DeviceData* dev = deviceOf(device);
  if (!dev) return;
  PFN_vkDestroyDevice destroy = dev->vt.DestroyDevice;
  destroyDeviceState(*dev);
  unregisterDevice(device);
  destroy(device, alloc);
}

VKAPI_ATTR void VKAPI_CALL GetDeviceQueue(VkDevice device, uint32_t family, uint32_t index, VkQueue* queue) {
  DeviceData* dev = deviceOf(device);
  dev->vt.GetDeviceQueue(device, family, index, queue);
  std::lock_guard lock(dev->mu);
  if (*queue) dev->queueFamilies[*queue] = family;
}

VKAPI_ATTR void VKAPI_CALL GetDeviceQueue2(VkDevice device, const VkDeviceQueueInfo2* info, VkQueue* queue) {
  DeviceData* dev = deviceOf(device);
  dev->vt.GetDeviceQueue2(device, info, queue);
  std::lock_guard lock(dev->mu);
  if (*queue) dev->queueFamilies[*queue] = info->queueFamilyIndex;
}

CmdState* DeviceData::cmd(VkCommandBuffer cb) {
  auto it = cmds.find(cb);
  return it == cmds.end() ? nullptr : it->second.get();
}

}  // namespace serlayer::rt
