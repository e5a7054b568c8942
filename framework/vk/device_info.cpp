#include "framework/vk/device_info.h"

#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

namespace ser {

namespace {

std::string versionString(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

// Links `next` at the front of `head`'s chain.
template <typename Head, typename Next>
void chain(Head& head, Next& next) {
  next.pNext = head.pNext;
  head.pNext = &next;
}

}  // namespace

DeviceInfo queryDeviceInfo(VkPhysicalDevice device, uint32_t index) {
  DeviceInfo info;
  info.handle = device;
  info.index = index;

  uint32_t count = 0;
  vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr);
  std::vector<VkExtensionProperties> exts(count);
  vkEnumerateDeviceExtensionProperties(device, nullptr, &count, exts.data());
  for (const auto& e : exts) info.extensions[e.extensionName] = e.specVersion;

  VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
  VkPhysicalDeviceRayTracingPipelinePropertiesKHR rt{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_PROPERTIES_KHR};
  VkPhysicalDeviceRayTracingInvocationReorderPropertiesEXT serExt{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_INVOCATION_REORDER_PROPERTIES_EXT};
  VkPhysicalDeviceRayTracingInvocationReorderPropertiesNV serNv{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_INVOCATION_REORDER_PROPERTIES_NV};
  VkPhysicalDeviceIDProperties id{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ID_PROPERTIES};
  VkPhysicalDevicePCIBusInfoPropertiesEXT pci{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PCI_BUS_INFO_PROPERTIES_EXT};
  chain(props, driver);
  chain(props, subgroup);
  chain(props, id);
  const bool hasPci = info.hasExtension(VK_EXT_PCI_BUS_INFO_EXTENSION_NAME);
  if (hasPci) chain(props, pci);
  const bool hasRt = info.hasExtension(VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME);
  const bool hasSerExt = info.hasExtension(VK_EXT_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME);
  const bool hasSerNv = info.hasExtension(VK_NV_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME);
  // Structures of extensions the device does not expose must not be chained (VUID-VkPhysicalDeviceProperties2-pNext-pNext).
  if (hasRt) chain(props, rt);
  if (hasSerExt) chain(props, serExt);
  if (hasSerNv) chain(props, serNv);
  vkGetPhysicalDeviceProperties2(device, &props);

  info.name = props.properties.deviceName;
  info.driverName = driver.driverName;
  info.driverId = driver.driverID;
  info.driverInfo = driver.driverInfo;
  info.driverVersion = props.properties.driverVersion;
  info.apiVersion = props.properties.apiVersion;
  info.vendorId = props.properties.vendorID;
  info.deviceId = props.properties.deviceID;
  info.uuid = formatUuid(id.deviceUUID);
  if (hasPci) info.pciBus = formatPciBus(pci.pciDomain, pci.pciBus, pci.pciDevice, pci.pciFunction);
  info.subgroupSize = subgroup.subgroupSize;
  info.subgroupStages = subgroup.supportedStages;
  info.subgroupOperations = subgroup.supportedOperations;

  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceAccelerationStructureFeaturesKHR as{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
  VkPhysicalDeviceRayTracingPipelineFeaturesKHR rtf{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_FEATURES_KHR};
  VkPhysicalDeviceRayQueryFeaturesKHR rq{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR};
  VkPhysicalDeviceRayTracingInvocationReorderFeaturesEXT serExtF{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_INVOCATION_REORDER_FEATURES_EXT};
  VkPhysicalDeviceRayTracingInvocationReorderFeaturesNV serNvF{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_INVOCATION_REORDER_FEATURES_NV};
  VkPhysicalDeviceRayTracingPositionFetchFeaturesKHR pf{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_POSITION_FETCH_FEATURES_KHR};
  VkPhysicalDeviceRayTracingMotionBlurFeaturesNV mb{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_MOTION_BLUR_FEATURES_NV};
  VkPhysicalDeviceRayTracingMaintenance1FeaturesKHR m1{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_MAINTENANCE_1_FEATURES_KHR};
  chain(features, v12);
  const bool hasAs = info.hasExtension(VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME);
  const bool hasRq = info.hasExtension(VK_KHR_RAY_QUERY_EXTENSION_NAME);
  const bool hasPf = info.hasExtension(VK_KHR_RAY_TRACING_POSITION_FETCH_EXTENSION_NAME);
  const bool hasMb = info.hasExtension(VK_NV_RAY_TRACING_MOTION_BLUR_EXTENSION_NAME);
  const bool hasM1 = info.hasExtension(VK_KHR_RAY_TRACING_MAINTENANCE_1_EXTENSION_NAME);
  if (hasAs) chain(features, as);
  if (hasRt) chain(features, rtf);
  if (hasRq) chain(features, rq);
  if (hasSerExt) chain(features, serExtF);
  if (hasSerNv) chain(features, serNvF);
  if (hasPf) chain(features, pf);
  if (hasMb) chain(features, mb);
  if (hasM1) chain(features, m1);
  vkGetPhysicalDeviceFeatures2(device, &features);

  const bool asOk = hasAs && as.accelerationStructure && v12.bufferDeviceAddress &&
                    info.hasExtension(VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME);
  const bool rtOk = asOk && hasRt && rtf.rayTracingPipeline;
  if (rtOk) info.supported.add(Feature::RayTracingPipeline);
  if (rtOk && rtf.rayTraversalPrimitiveCulling) info.supported.add(Feature::PrimitiveCulling);
  if (rtOk && rtf.rayTracingPipelineTraceRaysIndirect) info.supported.add(Feature::TraceRaysIndirect);
  if (rtOk && hasM1 && m1.rayTracingPipelineTraceRaysIndirect2) info.supported.add(Feature::TraceRaysIndirect2);
  if (asOk && hasRq && rq.rayQuery) info.supported.add(Feature::RayQuery);
  if (rtOk && hasSerExt && serExtF.rayTracingInvocationReorder) info.supported.add(Feature::SerExt);
  if (rtOk && hasSerNv && serNvF.rayTracingInvocationReorder) info.supported.add(Feature::SerNv);
  if (asOk && hasPf && pf.rayTracingPositionFetch) info.supported.add(Feature::PositionFetch);
  if (rtOk && hasMb && mb.rayTracingMotionBlur) info.supported.add(Feature::MotionBlur);
  if (features.features.shaderInt64) info.supported.add(Feature::ShaderInt64);
  if (features.features.shaderFloat64) info.supported.add(Feature::ShaderFloat64);
  if (v12.vulkanMemoryModel) info.supported.add(Feature::VulkanMemoryModel);

  if (hasRt)
    info.rayTracing = RayTracingLimits{rt.shaderGroupHandleSize, rt.shaderGroupHandleAlignment,
                                       rt.shaderGroupBaseAlignment, rt.maxShaderGroupStride,
                                       rt.maxRayRecursionDepth, rt.maxRayHitAttributeSize,
                                       rt.maxRayDispatchInvocationCount};
  if (hasRt)
    for (int i = 0; i < 3; ++i)
      info.rayTracing->maxLaunchSize[i] = uint64_t(props.properties.limits.maxComputeWorkGroupCount[i]) *
                                          props.properties.limits.maxComputeWorkGroupSize[i];
  if (hasSerExt)
    info.serExt = SerInfo{info.extensions[VK_EXT_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME],
                          serExtF.rayTracingInvocationReorder == VK_TRUE,
                          serExt.rayTracingInvocationReorderReorderingHint,
                          serExt.maxShaderBindingTableRecordIndex};
  if (hasSerNv)
    info.serNv = SerInfo{info.extensions[VK_NV_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME],
                         serNvF.rayTracingInvocationReorder == VK_TRUE,
                         serNv.rayTracingInvocationReorderReorderingHint, std::nullopt};
  return info;
}

std::optional<std::string> DeviceInfo::unsupportedReason(const FeatureSet& needed) const {
  std::string missing;
  for (Feature f : needed.list()) {
    if (supported.has(f)) continue;
    if (!missing.empty()) missing += ", ";
    missing += featureName(f);
  }
  if (missing.empty()) return std::nullopt;
  return missing + " not supported by " + name;
}

std::string DeviceInfo::driverVersionString() const {
  if (vendorId == 0x10DE)  // NVIDIA packs 10.8.8.6 bits
    return std::to_string(driverVersion >> 22) + "." + std::to_string((driverVersion >> 14) & 0xFF) + "." +
           std::to_string((driverVersion >> 6) & 0xFF);
  return versionString(driverVersion);
}

std::string DeviceInfo::apiVersionString() const { return versionString(apiVersion); }

std::string reorderModeName(VkRayTracingInvocationReorderModeEXT mode) {
  switch (mode) {
    case VK_RAY_TRACING_INVOCATION_REORDER_MODE_NONE_EXT: return "NONE";
    case VK_RAY_TRACING_INVOCATION_REORDER_MODE_REORDER_EXT: return "REORDER";
    default: return "invalid (" + std::to_string(static_cast<int>(mode)) + ")";
  }
}

namespace {

std::string yesNo(bool b) { return b ? "yes" : "no"; }

std::string serLine(const std::optional<SerInfo>& ser) {
  if (!ser) return "no";
  std::string s = "yes (spec version " + std::to_string(ser->specVersion) + ", feature " +
                  (ser->feature ? "VK_TRUE" : "VK_FALSE") + ", reordering hint " + reorderModeName(ser->hint);
  if (ser->maxShaderBindingTableRecordIndex)
    s += ", maxShaderBindingTableRecordIndex " + std::to_string(*ser->maxShaderBindingTableRecordIndex);
  return s + ")";
}

nlohmann::json serJson(const std::optional<SerInfo>& ser) {
  if (!ser) return {{"supported", false}};
  nlohmann::json j = {{"supported", true},
                      {"spec_version", ser->specVersion},
                      {"feature", ser->feature},
                      {"reordering_hint", reorderModeName(ser->hint)}};
  if (ser->maxShaderBindingTableRecordIndex)
    j["max_shader_binding_table_record_index"] = *ser->maxShaderBindingTableRecordIndex;
  return j;
}

}  // namespace

std::string formatUuid(const uint8_t (&uuid)[VK_UUID_SIZE]) {
  static_assert(VK_UUID_SIZE == 16);
  std::string s;
  char hexByte[3];
  for (size_t i = 0; i < VK_UUID_SIZE; ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) s += '-';
    std::snprintf(hexByte, sizeof hexByte, "%02x", uuid[i]);
    s += hexByte;
  }
  return s;
}

std::string formatPciBus(uint32_t domain, uint32_t bus, uint32_t device, uint32_t function) {
  char t[32];
  std::snprintf(t, sizeof t, "%04x:%02x:%02x.%x", domain, bus, device, function);
  return t;
}

std::string formatDeviceReport(const DeviceInfo& d) {
  std::ostringstream o;
  o << "Device " << d.index << ": " << d.name << "\n"
    << "  identity:             UUID " << d.uuid << (d.pciBus.empty() ? "" : ", PCI " + d.pciBus) << "\n"
    << "  driver:               " << d.driverName << " " << d.driverInfo << " (version "
    << d.driverVersionString() << ")\n"
    << "  Vulkan:               " << d.apiVersionString() << "\n"
    << "  ray tracing pipeline: " << yesNo(d.supported.has(Feature::RayTracingPipeline)) << "\n"
    << "  ray query:            " << yesNo(d.supported.has(Feature::RayQuery)) << "\n"
    << "  EXT SER:              " << serLine(d.serExt) << "\n"
    << "  NV SER:               " << serLine(d.serNv) << "\n"
    << "  SER emulation:        " << (d.serEmulation.empty() ? "no (SER, where present, is the driver's)" : d.serEmulation)
    << "\n";
  if (d.rayTracing)
    o << "  limits:               subgroup size " << d.subgroupSize << ", shaderGroupHandleSize "
      << d.rayTracing->shaderGroupHandleSize << ", maxRayRecursionDepth " << d.rayTracing->maxRayRecursionDepth
      << ", maxRayHitAttributeSize " << d.rayTracing->maxRayHitAttributeSize << "\n";
  return o.str();
}

nlohmann::json deviceReportJson(const DeviceInfo& d) {
  nlohmann::json j = {{"index", d.index},
                      {"name", d.name},
                      {"driver_name", d.driverName},
                      {"driver_info", d.driverInfo},
                      {"driver_version", d.driverVersionString()},
                      {"vulkan_version", d.apiVersionString()},
                      {"vendor_id", d.vendorId},
                      {"device_id", d.deviceId},
                      {"uuid", d.uuid},
                      {"pci_bus", d.pciBus},
                      {"subgroup_size", d.subgroupSize},
                      {"ray_tracing_pipeline", d.supported.has(Feature::RayTracingPipeline)},
                      {"ray_query", d.supported.has(Feature::RayQuery)},
                      {"position_fetch", d.supported.has(Feature::PositionFetch)},
                      {"motion_blur", d.supported.has(Feature::MotionBlur)},
                      {"primitive_culling", d.supported.has(Feature::PrimitiveCulling)},
                      {"ser_ext", serJson(d.serExt)},
                      {"ser_nv", serJson(d.serNv)},
                      {"ser_emulation", d.serEmulation.empty() ? nlohmann::json(nullptr) : nlohmann::json(d.serEmulation)}};
  return j;
}

}  // namespace ser
