#include "runtime_fixture.h"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include <algorithm>
#include <cstring>
#include <cstddef>
#include <iostream>

namespace serlayer::test {

namespace {

VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                         VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* d,
                                         void*) {
  // The emulation layer's own refusals (issue 26 item 6) come through the application's messengers too.
  if (d->pMessageIdName && std::strcmp(d->pMessageIdName, "VK_LAYER_SER_emulation") == 0) {
    std::lock_guard lock(RuntimeTest::messagesMutex);
    RuntimeTest::layerMessages.push_back(d->pMessage ? d->pMessage : "");
    return VK_FALSE;
  }
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    ++RuntimeTest::validationErrors;
    std::cerr << "validation error: " << d->pMessage << "\n";
  }
  return VK_FALSE;
}

bool layerPresent(const char* name) {
  uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> v(n);
  vkEnumerateInstanceLayerProperties(&n, v.data());
  for (auto& l : v)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

}  // namespace

void RuntimeTest::SetUp() {
  ASSERT_EQ(volkInitialize(), VK_SUCCESS);
  ASSERT_TRUE(layerPresent("VK_LAYER_SER_emulation")) << "VK_ADD_LAYER_PATH must name <build>/layer";
  validation = layerPresent("VK_LAYER_KHRONOS_validation");
  // Order in ppEnabledLayerNames: the first is closest to the application.
  std::vector<const char*> layers = {"VK_LAYER_SER_emulation"};
  if (validation) layers.push_back("VK_LAYER_KHRONOS_validation");
  // VK_EXT_debug_utils is the loader's: a messenger always (validation's errors, the layer's refusals).
  std::vector<const char*> exts = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME};
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  ici.enabledLayerCount = uint32_t(layers.size());
  ici.ppEnabledLayerNames = layers.data();
  ici.enabledExtensionCount = uint32_t(exts.size());
  ici.ppEnabledExtensionNames = exts.data();
  ASSERT_EQ(vkCreateInstance(&ici, nullptr, &instance), VK_SUCCESS);
  volkLoadInstance(instance);
  {
    VkDebugUtilsMessengerCreateInfoEXT mci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
    mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
    mci.pfnUserCallback = onMessage;
    ASSERT_EQ(vkCreateDebugUtilsMessengerEXT(instance, &mci, nullptr, &messenger), VK_SUCCESS);
  }
  uint32_t n = 0;
  vkEnumeratePhysicalDevices(instance, &n, nullptr);
  ASSERT_GT(n, 0u);
  std::vector<VkPhysicalDevice> pds(n);
  vkEnumeratePhysicalDevices(instance, &n, pds.data());
  physical = pds[0];

  uint32_t qn = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &qn, nullptr);
  std::vector<VkQueueFamilyProperties> qf(qn);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &qn, qf.data());
  for (family = 0; family < qn && !(qf[family].queueFlags & VK_QUEUE_COMPUTE_BIT); ++family) {}
  ASSERT_LT(family, qn);

  VkPhysicalDeviceRayTracingInvocationReorderFeaturesNV nv{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_INVOCATION_REORDER_FEATURES_NV};
  nv.rayTracingInvocationReorder = VK_TRUE;
  VkPhysicalDeviceRayTracingInvocationReorderFeaturesEXT ext{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_INVOCATION_REORDER_FEATURES_EXT, &nv};
  ext.rayTracingInvocationReorder = VK_TRUE;
  VkPhysicalDeviceAccelerationStructureFeaturesKHR as{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR, &ext};
  as.accelerationStructure = VK_TRUE;
  VkPhysicalDeviceRayTracingPipelineFeaturesKHR rt{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_FEATURES_KHR, &as};
  rt.rayTracingPipeline = VK_TRUE;
  // maintenance4: a pipeline layout may be destroyed once its pipelines exist (a test relies on it).
  // Where the device has them: maintenance5 (VkPipelineCreateFlags2CreateInfo) and nested command buffers.
  uint32_t en = 0;
  vkEnumerateDeviceExtensionProperties(physical, nullptr, &en, nullptr);
  std::vector<VkExtensionProperties> available(en);
  vkEnumerateDeviceExtensionProperties(physical, nullptr, &en, available.data());
  auto has = [&](const char* name) {
    return std::any_of(available.begin(), available.end(), [&](auto& e) { return std::strcmp(e.extensionName, name) == 0; });
  };
  maintenance5 = has(VK_KHR_MAINTENANCE_5_EXTENSION_NAME);
  rtMaintenance1 = has(VK_KHR_RAY_TRACING_MAINTENANCE_1_EXTENSION_NAME);
  nestedCommandBuffers = has(VK_EXT_NESTED_COMMAND_BUFFER_EXTENSION_NAME);
  VkPhysicalDeviceMaintenance5FeaturesKHR m5{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_5_FEATURES_KHR, &rt};
  m5.maintenance5 = VK_TRUE;
  VkPhysicalDeviceNestedCommandBufferFeaturesEXT nested{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_NESTED_COMMAND_BUFFER_FEATURES_EXT,
                                                        maintenance5 ? static_cast<void*>(&m5) : &rt};
  nested.nestedCommandBuffer = VK_TRUE;
  void* extra = nestedCommandBuffers ? static_cast<void*>(&nested) : maintenance5 ? static_cast<void*>(&m5) : &rt;
  VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES, extra};
  v13.maintenance4 = VK_TRUE;
  VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &v13};
  v12.bufferDeviceAddress = VK_TRUE;
  std::vector<const char*> dexts = {VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME, VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME,
                                    VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME,
                                    VK_EXT_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME,
                                    VK_NV_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME};
  if (maintenance5) dexts.push_back(VK_KHR_MAINTENANCE_5_EXTENSION_NAME);
  if (nestedCommandBuffers) dexts.push_back(VK_EXT_NESTED_COMMAND_BUFFER_EXTENSION_NAME);
  // vkCmdTraceRaysIndirect2KHR, where the device has it.
  VkPhysicalDeviceRayTracingMaintenance1FeaturesKHR m1{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_MAINTENANCE_1_FEATURES_KHR};
  if (rtMaintenance1) {
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &m1};
    vkGetPhysicalDeviceFeatures2(physical, &f2);
    rtMaintenance1 = m1.rayTracingPipelineTraceRaysIndirect2 == VK_TRUE;
    m1 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_MAINTENANCE_1_FEATURES_KHR, &v12};
    m1.rayTracingPipelineTraceRaysIndirect2 = VK_TRUE;
  }
  if (rtMaintenance1) dexts.push_back(VK_KHR_RAY_TRACING_MAINTENANCE_1_EXTENSION_NAME);
  ASSERT_EQ(createDevice(rtMaintenance1 ? static_cast<const void*>(&m1) : &v12, dexts, &device), VK_SUCCESS);
  volkLoadDevice(device);
  vkGetDeviceQueue(device, family, 0, &queue);
  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pci.queueFamilyIndex = family;
  ASSERT_EQ(vkCreateCommandPool(device, &pci, nullptr, &pool), VK_SUCCESS);
  rtProps = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_PROPERTIES_KHR};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &rtProps};
  vkGetPhysicalDeviceProperties2(physical, &p2);
  validationErrors = 0;
  std::lock_guard lock(messagesMutex);
  layerMessages.clear();
}

VkResult RuntimeTest::createDevice(const void* next, std::span<const char* const> extensions, VkDevice* out) {
  const float prio = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = family;
  qci.queueCount = 1;
  qci.pQueuePriorities = &prio;
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, next};
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.enabledExtensionCount = uint32_t(extensions.size());
  dci.ppEnabledExtensionNames = extensions.data();
  return vkCreateDevice(physical, &dci, nullptr, out);
}

void RuntimeTest::TearDown() {
  if (device) {
    vkDeviceWaitIdle(device);
    vkDestroyCommandPool(device, pool, nullptr);
    vkDestroyDevice(device, nullptr);
  }
  if (messenger) vkDestroyDebugUtilsMessengerEXT(instance, messenger, nullptr);
  if (instance) vkDestroyInstance(instance, nullptr);
  // Every command the layer emits is seen by the validation layer below it.
  EXPECT_EQ(validationErrors, 0u) << "validation errors (see stderr)";
  if (!validation) std::cerr << "note: VK_LAYER_KHRONOS_validation not found; validation not checked\n";
}

HostBuffer RuntimeTest::createBuffer(VkDeviceSize size, VkBufferUsageFlags usage) {
  HostBuffer b;
  b.size = size;
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = size;
  bci.usage = usage | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
  EXPECT_EQ(vkCreateBuffer(device, &bci, nullptr, &b.buffer), VK_SUCCESS);
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device, b.buffer, &req);
  VkPhysicalDeviceMemoryProperties mp;
  vkGetPhysicalDeviceMemoryProperties(physical, &mp);
  uint32_t type = 0;
  const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  while (type < mp.memoryTypeCount && (!(req.memoryTypeBits & (1u << type)) || (mp.memoryTypes[type].propertyFlags & want) != want)) ++type;
  VkMemoryAllocateFlagsInfo flags{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO};
  flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, &flags};
  mai.allocationSize = req.size;
  mai.memoryTypeIndex = type;
  EXPECT_EQ(vkAllocateMemory(device, &mai, nullptr, &b.memory), VK_SUCCESS);
  vkBindBufferMemory(device, b.buffer, b.memory, 0);
  vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped);
  VkBufferDeviceAddressInfo ai{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO};
  ai.buffer = b.buffer;
  b.address = vkGetBufferDeviceAddress(device, &ai);
  return b;
}

void RuntimeTest::destroy(HostBuffer& b) {
  vkDestroyBuffer(device, b.buffer, nullptr);
  vkFreeMemory(device, b.memory, nullptr);
  b = {};
}

VkResult RuntimeTest::allocateCommandBuffer(VkCommandBuffer* cb) {
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = pool;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  return vkAllocateCommandBuffers(device, &ai, cb);
}

VkResult RuntimeTest::submitRecorded(VkCommandBuffer cb) {
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cb;
  if (VkResult r = vkQueueSubmit(queue, 1, &si, VK_NULL_HANDLE); r != VK_SUCCESS) return r;
  return vkQueueWaitIdle(queue);
}

void RuntimeTest::submitAndWait(const std::function<void(VkCommandBuffer)>& fn) {
  VkCommandBuffer cb;
  ASSERT_EQ(allocateCommandBuffer(&cb), VK_SUCCESS);
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vkBeginCommandBuffer(cb, &bi);
  fn(cb);
  ASSERT_EQ(vkEndCommandBuffer(cb), VK_SUCCESS);
  ASSERT_EQ(submitRecorded(cb), VK_SUCCESS);
  vkFreeCommandBuffers(device, pool, 1, &cb);
}

Accel RuntimeTest::buildAccel(VkCommandBuffer cb, const VkAccelerationStructureGeometryKHR& geometry,
                              VkAccelerationStructureTypeKHR type, uint32_t count, uint32_t primitiveOffset,
                              HostBuffer& scratch) {
  VkAccelerationStructureBuildGeometryInfoKHR info{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR};
  info.type = type;
  info.mode = VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
  info.geometryCount = 1;
  info.pGeometries = &geometry;
  VkAccelerationStructureBuildSizesInfoKHR sizes{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR};
  vkGetAccelerationStructureBuildSizesKHR(device, VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &info, &count, &sizes);
  Accel a;
  a.storage = createBuffer(sizes.accelerationStructureSize, VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR);
  VkAccelerationStructureCreateInfoKHR ci{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR};
  ci.buffer = a.storage.buffer;
  ci.size = sizes.accelerationStructureSize;
  ci.type = type;
  EXPECT_EQ(vkCreateAccelerationStructureKHR(device, &ci, nullptr, &a.as), VK_SUCCESS);
  VkAccelerationStructureDeviceAddressInfoKHR ai{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR};
  ai.accelerationStructure = a.as;
  a.address = vkGetAccelerationStructureDeviceAddressKHR(device, &ai);
  scratch = createBuffer(sizes.buildScratchSize + 256, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  info.dstAccelerationStructure = a.as;
  info.scratchData.deviceAddress = (scratch.address + 255) / 256 * 256;
  VkAccelerationStructureBuildRangeInfoKHR range{count, primitiveOffset, 0, 0};
  const VkAccelerationStructureBuildRangeInfoKHR* pRange = &range;
  vkCmdBuildAccelerationStructuresKHR(cb, 1, &info, &pRange);
  return a;
}

VkPipeline RuntimeTest::createPipeline(VkPipelineLayout layout, const std::vector<ShaderStage>& stages,
                                       const std::vector<VkRayTracingShaderGroupCreateInfoKHR>& groups) {
  VkPipeline p = VK_NULL_HANDLE;
  EXPECT_EQ(tryCreatePipeline(layout, stages, groups, 1, false, &p), VK_SUCCESS);
  return p;
}

VkResult RuntimeTest::tryCreatePipeline(VkPipelineLayout layout, const std::vector<ShaderStage>& stages,
                                        const std::vector<VkRayTracingShaderGroupCreateInfoKHR>& groups,
                                        uint32_t depth, bool dynamicStack, VkPipeline* out, VkPipelineCreateFlags flags,
                                        const void* next) {
  std::vector<VkShaderModule> modules;
  std::vector<VkPipelineShaderStageCreateInfo> infos;
  for (const ShaderStage& s : stages) {
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = s.spirv.size() * 4;
    ci.pCode = s.spirv.data();
    VkShaderModule m = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateShaderModule(device, &ci, nullptr, &m), VK_SUCCESS);
    modules.push_back(m);
    VkPipelineShaderStageCreateInfo st{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    st.stage = s.stage;
    st.module = m;
    st.pName = "main";
    infos.push_back(st);
  }
  VkRayTracingPipelineCreateInfoKHR pci{VK_STRUCTURE_TYPE_RAY_TRACING_PIPELINE_CREATE_INFO_KHR, next};
  pci.flags = flags;
  pci.stageCount = uint32_t(infos.size());
  pci.pStages = infos.data();
  pci.groupCount = uint32_t(groups.size());
  pci.pGroups = groups.data();
  pci.maxPipelineRayRecursionDepth = depth;
  pci.layout = layout;
  const VkDynamicState stack = VK_DYNAMIC_STATE_RAY_TRACING_PIPELINE_STACK_SIZE_KHR;
  VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dyn.dynamicStateCount = 1;
  dyn.pDynamicStates = &stack;
  if (dynamicStack) pci.pDynamicState = &dyn;
  *out = VK_NULL_HANDLE;
  const VkResult r = vkCreateRayTracingPipelinesKHR(device, VK_NULL_HANDLE, VK_NULL_HANDLE, 1, &pci, nullptr, out);
  for (VkShaderModule m : modules) vkDestroyShaderModule(device, m, nullptr);
  return r;
}

VkRayTracingShaderGroupCreateInfoKHR RuntimeTest::group(VkRayTracingShaderGroupTypeKHR type, uint32_t general,
                                                        uint32_t closestHit, uint32_t intersection) {
  VkRayTracingShaderGroupCreateInfoKHR g{VK_STRUCTURE_TYPE_RAY_TRACING_SHADER_GROUP_CREATE_INFO_KHR};
  g.type = type;
  g.generalShader = general;
  g.closestHitShader = closestHit;
  g.anyHitShader = VK_SHADER_UNUSED_KHR;
  g.intersectionShader = intersection;
  return g;
}

void RuntimeTest::destroyAccel(Accel& a) {
  vkDestroyAccelerationStructureKHR(device, a.as, nullptr);
  destroy(a.storage);
}

Accel RuntimeTest::buildTriangleBlas() {
  const float verts[9] = {-1, -1, 0, 1, -1, 0, 0, 1, 0};
  HostBuffer vb = createBuffer(sizeof verts, VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR);
  std::memcpy(vb.mapped, verts, sizeof verts);
  VkAccelerationStructureGeometryKHR tri{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
  tri.geometryType = VK_GEOMETRY_TYPE_TRIANGLES_KHR;
  tri.geometry.triangles = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_TRIANGLES_DATA_KHR};
  tri.geometry.triangles.vertexFormat = VK_FORMAT_R32G32B32_SFLOAT;
  tri.geometry.triangles.vertexData.deviceAddress = vb.address;
  tri.geometry.triangles.vertexStride = 12;
  tri.geometry.triangles.maxVertex = 2;
  tri.geometry.triangles.indexType = VK_INDEX_TYPE_NONE_KHR;
  HostBuffer scratch;
  Accel blas;
  submitAndWait([&](VkCommandBuffer cb) { blas = buildAccel(cb, tri, VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, 1, 0, scratch); });
  destroy(scratch);
  destroy(vb);
  return blas;
}

Accel RuntimeTest::buildTlas(std::span<const VkAccelerationStructureInstanceKHR> instances, uint32_t first) {
  HostBuffer inst = createBuffer(instances.size_bytes(), VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR);
  std::memcpy(inst.mapped, instances.data(), instances.size_bytes());
  VkAccelerationStructureGeometryKHR top{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
  top.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
  top.geometry.instances = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR};
  top.geometry.instances.data.deviceAddress = inst.address;
  HostBuffer scratch;
  Accel tlas;
  submitAndWait([&](VkCommandBuffer cb) {
    tlas = buildAccel(cb, top, VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, uint32_t(instances.size()) - first,
                      first * uint32_t(sizeof(VkAccelerationStructureInstanceKHR)), scratch);
  });
  destroy(inst);
  destroy(scratch);
  return tlas;
}

VkAccelerationStructureInstanceKHR RuntimeTest::identityInstance(VkDeviceAddress blas, uint32_t customIndex, float x) {
  VkAccelerationStructureInstanceKHR v{};
  v.transform.matrix[0][0] = v.transform.matrix[1][1] = v.transform.matrix[2][2] = 1.0f;
  v.transform.matrix[0][3] = x;
  v.instanceCustomIndex = customIndex;
  v.mask = 0xFF;
  v.accelerationStructureReference = blas;
  return v;
}

VkResult RuntimeTest::createUnbuiltTlas(const HostBuffer& storage, uint32_t slot, VkAccelerationStructureKHR* out) {
  VkAccelerationStructureCreateInfoKHR ci{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR};
  ci.buffer = storage.buffer;
  ci.offset = VkDeviceSize(slot) * 4096;  // VUID-VkAccelerationStructureCreateInfoKHR-offset-03734: a multiple of 256
  ci.size = 4096;
  ci.type = VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR;
  return vkCreateAccelerationStructureKHR(device, &ci, nullptr, out);
}

VkResult RuntimeTest::createOutSetLayout(bool tlas, VkDescriptorSetLayout* dsl) {
  const VkDescriptorSetLayoutBinding bindings[2] = {
      {0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_RAYGEN_BIT_KHR},
      {1, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1, VK_SHADER_STAGE_RAYGEN_BIT_KHR}};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  dslci.bindingCount = tlas ? 2 : 1;
  dslci.pBindings = bindings;
  return vkCreateDescriptorSetLayout(device, &dslci, nullptr, dsl);
}

VkResult RuntimeTest::allocateOutSet(VkDescriptorSetLayout dsl, const HostBuffer& out, const VkAccelerationStructureKHR* tlas,
                                     VkDescriptorPool* pool, VkDescriptorSet* set) {
  const uint32_t n = tlas ? 2 : 1;
  const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}, {VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1}};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dpci.maxSets = 1;
  dpci.poolSizeCount = n;
  dpci.pPoolSizes = sizes;
  if (VkResult r = vkCreateDescriptorPool(device, &dpci, nullptr, pool); r != VK_SUCCESS) return r;
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  dsai.descriptorPool = *pool;
  dsai.descriptorSetCount = 1;
  dsai.pSetLayouts = &dsl;
  if (VkResult r = vkAllocateDescriptorSets(device, &dsai, set); r != VK_SUCCESS) return r;
  const VkDescriptorBufferInfo dbi{out.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSetAccelerationStructureKHR was{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_ACCELERATION_STRUCTURE_KHR};
  was.accelerationStructureCount = 1;
  was.pAccelerationStructures = tlas;
  VkWriteDescriptorSet w[2] = {{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, &was}};
  w[0].dstSet = *set;
  w[0].descriptorCount = 1;
  w[0].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  w[0].pBufferInfo = &dbi;
  w[1].dstSet = *set;
  w[1].dstBinding = 1;
  w[1].descriptorCount = 1;
  w[1].descriptorType = VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
  vkUpdateDescriptorSets(device, n, w, 0, nullptr);
  return VK_SUCCESS;
}

VkResult RuntimeTest::createPipelineLayout(VkDescriptorSetLayout dsl, const std::vector<VkPushConstantRange>& ranges,
                                           VkPipelineLayout* layout) {
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  plci.setLayoutCount = 1;
  plci.pSetLayouts = &dsl;
  plci.pushConstantRangeCount = uint32_t(ranges.size());
  plci.pPushConstantRanges = ranges.data();
  return vkCreatePipelineLayout(device, &plci, nullptr, layout);
}

VkPipeline RuntimeTest::createRaygenPipeline(VkPipelineLayout layout, const std::vector<uint32_t>& raygen) {
  return createPipeline(layout, {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, raygen}}, {group(VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR, 0)});
}

VkResult RuntimeTest::createSbt(VkPipeline pipeline, uint32_t groups, VkDeviceSize size, Sbt& sbt) {
  const uint32_t hs = rtProps.shaderGroupHandleSize, base = rtProps.shaderGroupBaseAlignment;
  sbt.buffer = createBuffer(size, VK_BUFFER_USAGE_SHADER_BINDING_TABLE_BIT_KHR);
  sbt.start = (sbt.buffer.address + base - 1) / base * base;
  std::vector<uint8_t> handles(std::size_t(groups) * hs);
  const VkResult r = vkGetRayTracingShaderGroupHandlesKHR(device, pipeline, 0, groups, handles.size(), handles.data());
  auto* bytes = static_cast<uint8_t*>(sbt.buffer.mapped) + (sbt.start - sbt.buffer.address);
  for (uint32_t g = 0; g < groups; ++g) std::memcpy(bytes + g * base, &handles[g * hs], hs);
  return r;
}

void RuntimeTest::hostReadBarrier(VkCommandBuffer cb) {
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT};
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

void RuntimeTest::destroyRaygen(Sbt& sbt, HostBuffer& out, VkDescriptorPool dpool, VkPipeline pipeline,
                                VkPipelineLayout layout, VkDescriptorSetLayout dsl) {
  destroy(sbt.buffer);
  destroy(out);
  vkDestroyDescriptorPool(device, dpool, nullptr);
  vkDestroyPipeline(device, pipeline, nullptr);
  vkDestroyPipelineLayout(device, layout, nullptr);
  vkDestroyDescriptorSetLayout(device, dsl, nullptr);
}

std::vector<uint32_t> RuntimeTest::compile(const std::string& glsl, VkShaderStageFlagBits stage) {
  static const bool init = glslang::InitializeProcess();
  (void)init;
  const EShLanguage lang = stage == VK_SHADER_STAGE_RAYGEN_BIT_KHR         ? EShLangRayGen
                           : stage == VK_SHADER_STAGE_MISS_BIT_KHR         ? EShLangMiss
                           : stage == VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR  ? EShLangClosestHit
                           : stage == VK_SHADER_STAGE_INTERSECTION_BIT_KHR ? EShLangIntersect
                           : stage == VK_SHADER_STAGE_COMPUTE_BIT          ? EShLangCompute
                                                                           : EShLangAnyHit;
  glslang::TShader shader(lang);
  const char* src = glsl.c_str();
  shader.setStrings(&src, 1);
  shader.setEnvInput(glslang::EShSourceGlsl, lang, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_3);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_6);
  if (!shader.parse(GetDefaultResources(), 460, false, EShMsgDefault)) {
    ADD_FAILURE() << shader.getInfoLog();
    return {};
  }
  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(EShMsgDefault)) {
    ADD_FAILURE() << program.getInfoLog();
    return {};
  }
  std::vector<uint32_t> spirv;
  glslang::GlslangToSpv(*program.getIntermediate(lang), spirv);
  return spirv;
}

}  // namespace serlayer::test
