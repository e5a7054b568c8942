#include "framework/vk/device.h"

#include <cstdlib>

#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "framework/vk/check.h"

namespace ser {

namespace {

constexpr long kMaxGpuTimeoutMs = 3600000;  // --gpu-timeout's bound, an hour

// SER_GPU_TIMEOUT_MS: digits only (strtol took "garbage" as 0 and "-5" as -5, both then 60 s) and at most an hour
// (18446744073710 ms overflowed the nanoseconds of the wait into an instant timeout).
std::optional<long> gpuTimeoutMs(const char* v) {
  const std::string text = v;
  if (text.empty() || text.size() > 7 || text.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  const long ms = std::stol(text);
  if (ms < 1 || ms > kMaxGpuTimeoutMs) return std::nullopt;
  return ms;
}

std::mutex& abandonedMutex() {
  static std::mutex m;
  return m;
}
std::set<VkDevice>& abandoned() {
  static std::set<VkDevice> s;
  return s;
}

}  // namespace

std::chrono::milliseconds gpuTimeout() {
  static const std::chrono::milliseconds t = [] {
    const char* v = std::getenv("SER_GPU_TIMEOUT_MS");
    const std::optional<long> ms = v && *v ? gpuTimeoutMs(v) : std::nullopt;
    return std::chrono::milliseconds(ms ? *ms : 60000);
  }();
  return t;
}

std::optional<std::string> gpuTimeoutSettingError() {
  const char* v = std::getenv("SER_GPU_TIMEOUT_MS");
  if (!v || !*v || gpuTimeoutMs(v)) return std::nullopt;
  std::string shown;
  for (const char c : std::string(v).substr(0, 40)) shown += c >= 0x20 && c < 0x7f ? c : '?';
  return "SER_GPU_TIMEOUT_MS='" + shown + "' is not a whole number of milliseconds from 1 to " +
         std::to_string(kMaxGpuTimeoutMs) + " (--gpu-timeout S sets it in seconds)";
}

bool deviceAbandoned(VkDevice device) {
  const std::lock_guard lock(abandonedMutex());
  return abandoned().count(device) > 0;
}

bool anyDeviceAbandoned() {
  const std::lock_guard lock(abandonedMutex());
  return !abandoned().empty();
}

namespace {

uint32_t findComputeQueue(VkPhysicalDevice physical) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, families.data());
  for (uint32_t i = 0; i < count; ++i)
    if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) return i;
  throw NotSupportedError("the device has no compute queue");
}

}  // namespace

Device::Device(const DeviceInfo& info, FeatureSet features) : info_(info), features_(features) {
  if (auto reason = info.unsupportedReason(features)) throw NotSupportedError(*reason);

  std::set<std::string> names;
  for (Feature f : features.list())
    for (const char* e : featureExtensions(f)) names.insert(e);
  std::vector<const char*> extensions;
  for (const std::string& n : names) extensions.push_back(n.c_str());

  // Only the structures of the features asked for are chained, so each case runs on a device with
  // nothing enabled that it did not ask for.
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceAccelerationStructureFeaturesKHR as{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
  VkPhysicalDeviceRayTracingPipelineFeaturesKHR rt{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_FEATURES_KHR};
  VkPhysicalDeviceRayQueryFeaturesKHR rq{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR};
  VkPhysicalDeviceRayTracingInvocationReorderFeaturesEXT serExt{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_INVOCATION_REORDER_FEATURES_EXT};
  VkPhysicalDeviceRayTracingInvocationReorderFeaturesNV serNv{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_INVOCATION_REORDER_FEATURES_NV};
  VkPhysicalDeviceRayTracingPositionFetchFeaturesKHR pf{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_POSITION_FETCH_FEATURES_KHR};
  VkPhysicalDeviceRayTracingMotionBlurFeaturesNV mb{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_MOTION_BLUR_FEATURES_NV};
  VkPhysicalDeviceRayTracingMaintenance1FeaturesKHR m1{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_MAINTENANCE_1_FEATURES_KHR};
  void** tail = &f2.pNext;
  auto link = [&](auto& s) { *tail = &s; tail = &s.pNext; };
  link(v12);
  // Storage buffers of the suite's shaders are written with scalar layout (shared structs are checked
  // with static_assert on the C++ side), and device addresses carry shader record reads.
  v12.scalarBlockLayout = VK_TRUE;
  v12.vulkanMemoryModel = features.has(Feature::VulkanMemoryModel);
  const bool anyAs = features.has(Feature::RayTracingPipeline) || features.has(Feature::RayQuery) ||
                     features.has(Feature::SerExt) || features.has(Feature::SerNv) ||
                     features.has(Feature::PositionFetch) || features.has(Feature::MotionBlur) ||
                     features.has(Feature::PrimitiveCulling) || features.has(Feature::TraceRaysIndirect) ||
                     features.has(Feature::TraceRaysIndirect2);
  if (anyAs) {
    v12.bufferDeviceAddress = VK_TRUE;
    as.accelerationStructure = VK_TRUE;
    link(as);
  }
  if (features.has(Feature::RayTracingPipeline) || features.has(Feature::SerExt) ||
      features.has(Feature::SerNv) || features.has(Feature::MotionBlur) || features.has(Feature::PrimitiveCulling) ||
      features.has(Feature::TraceRaysIndirect) || features.has(Feature::TraceRaysIndirect2)) {
    rt.rayTracingPipeline = VK_TRUE;
    rt.rayTraversalPrimitiveCulling = features.has(Feature::PrimitiveCulling);
    rt.rayTracingPipelineTraceRaysIndirect = features.has(Feature::TraceRaysIndirect);
    link(rt);
  }
  if (features.has(Feature::RayQuery)) { rq.rayQuery = VK_TRUE; link(rq); }
  if (features.has(Feature::SerExt)) { serExt.rayTracingInvocationReorder = VK_TRUE; link(serExt); }
  if (features.has(Feature::SerNv)) { serNv.rayTracingInvocationReorder = VK_TRUE; link(serNv); }
  if (features.has(Feature::PositionFetch)) { pf.rayTracingPositionFetch = VK_TRUE; link(pf); }
  if (features.has(Feature::MotionBlur)) { mb.rayTracingMotionBlur = VK_TRUE; link(mb); }
  if (features.has(Feature::TraceRaysIndirect2)) { m1.rayTracingPipelineTraceRaysIndirect2 = VK_TRUE; link(m1); }
  f2.features.shaderInt64 = features.has(Feature::ShaderInt64);
  f2.features.shaderFloat64 = features.has(Feature::ShaderFloat64);

  queueFamily_ = findComputeQueue(info.handle);
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue.queueFamilyIndex = queueFamily_;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  VkDeviceCreateInfo create{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  create.pNext = &f2;
  create.queueCreateInfoCount = 1;
  create.pQueueCreateInfos = &queue;
  create.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  create.ppEnabledExtensionNames = extensions.data();
  SER_VK(vkCreateDevice(info.handle, &create, nullptr, &device_));
  // One device at a time is current: volk's global entry points dispatch straight to it.
  volkLoadDevice(device_);
  vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);
  vkGetPhysicalDeviceMemoryProperties(info.handle, &memory_);

  VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pool.queueFamilyIndex = queueFamily_;
  SER_VK(vkCreateCommandPool(device_, &pool, nullptr, &pool_));
  VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  SER_VK(vkCreateFence(device_, &fence, nullptr, &fence_));
}

Device::~Device() {
  if (!device_ || deviceAbandoned(device_)) return;
  vkDeviceWaitIdle(device_);
  vkDestroyFence(device_, fence_, nullptr);
  vkDestroyCommandPool(device_, pool_, nullptr);
  vkDestroyDevice(device_, nullptr);
}

uint32_t Device::memoryType(uint32_t typeBits, VkMemoryPropertyFlags flags) const {
  for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
    if ((typeBits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & flags) == flags) return i;
  throw NotSupportedError("no memory type with property flags " + std::to_string(flags));
}

void Device::submit(const std::function<void(VkCommandBuffer)>& record, std::chrono::milliseconds timeout) {
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = pool_;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  SER_VK(vkAllocateCommandBuffers(device_, &alloc, &cmd));
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  SER_VK(vkBeginCommandBuffer(cmd, &begin));
  record(cmd);
  SER_VK(vkEndCommandBuffer(cmd));
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  SER_VK(vkResetFences(device_, 1, &fence_));
  SER_VK(vkQueueSubmit(queue_, 1, &submit, fence_));
  if (timeout.count() == 0) timeout = gpuTimeout();
  const auto waitNs = static_cast<uint64_t>(std::chrono::nanoseconds(timeout).count());
  VkResult r = vkWaitForFences(device_, 1, &fence_, VK_TRUE, waitNs);
  if (r == VK_TIMEOUT) {
    // The submission still runs, and the case unwinding destroys what it uses (buffers, pipeline, acceleration
    // structures): the GPU would use freed memory (lavapipe segfaulted). So it gets as long again to end; if it
    // still has not, the device is abandoned (its objects are leaked, never destroyed under the GPU). Either way
    // the session makes a new device for the next case (Session::resetDevice).
    std::string what = "the GPU did not finish a submission within " + std::to_string(timeout.count()) + " ms";
    const VkResult late = vkWaitForFences(device_, 1, &fence_, VK_TRUE, waitNs);
    if (late == VK_TIMEOUT) {
      const std::lock_guard lock(abandonedMutex());
      abandoned().insert(device_);
      what += ", nor in as long again: the device was abandoned";
    } else {
      if (late == VK_SUCCESS) vkFreeCommandBuffers(device_, pool_, 1, &cmd);
      what += " (it ended " + std::string(late == VK_SUCCESS ? "within as long again" : "with " + vkResultName(late)) +
              "; the device is made again)";
    }
    throw GpuTimeoutError(what);
  }
  if (r != VK_SUCCESS) throwVulkanError("vkWaitForFences", r, __FILE__, __LINE__);
  vkFreeCommandBuffers(device_, pool_, 1, &cmd);
}

}  // namespace ser
