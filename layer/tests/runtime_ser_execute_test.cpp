// Test a hit-object trace and execute through the whole emulation: lowering, capture closest-hit and
// miss, the TLAS instance copy (SBT record of the hit), and the selector for the execute.
#include <cstring>

#include "runtime_fixture.h"

namespace serlayer::test {
namespace {

using RuntimeSerExecute = RuntimeTest;

// Ray i starts at x = 5 i: the TLAS below has instances at x = 0 and x = 10, so rays 0 and 2 hit, ray 1
// misses. The trace alone runs neither closest-hit nor miss; the execute runs the recorded one.
const char* kRaygen = R"(#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_shader_invocation_reorder : require
layout(set = 0, binding = 0) buffer Out { uint o[]; };
layout(set = 0, binding = 1) uniform accelerationStructureEXT tlas;
layout(location = 0) rayPayloadEXT uint payload;
hitObjectEXT h;
void main() {
  uint id = gl_LaunchIDEXT.x;
  payload = 0u;
  hitObjectTraceRayEXT(h, tlas, gl_RayFlagsOpaqueEXT, 0xFFu, 0u, 0u, 0u, vec3(5.0 * float(id), 0.0, -1.0), 0.0,
                       vec3(0.0, 0.0, 1.0), 10.0, 0);
  o[4u * id + 0u] = hitObjectIsHitEXT(h) ? 1u : (hitObjectIsMissEXT(h) ? 2u : 0u);
  o[4u * id + 1u] = hitObjectIsHitEXT(h) ? uint(hitObjectGetInstanceCustomIndexEXT(h)) : 0u;
  o[4u * id + 2u] = payload;  // the trace alone runs no closest-hit or miss
  hitObjectExecuteShaderEXT(h, 0);
  o[4u * id + 3u] = payload;
})";

const char* kClosestHit = R"(#version 460
#extension GL_EXT_ray_tracing : require
layout(location = 0) rayPayloadInEXT uint payload;
void main() { payload = 1000u + uint(gl_InstanceCustomIndexEXT); })";

const char* kMiss = R"(#version 460
#extension GL_EXT_ray_tracing : require
layout(location = 0) rayPayloadInEXT uint payload;
void main() { payload = 7u; })";

TEST_F(RuntimeSerExecute, TraceThenExecuteRunsTheRightShader) {
  // Scene: one triangle BLAS, two instances (custom index 49 at x = 0, 50 at x = 10).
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
  HostBuffer s1, s2;
  Accel blas, tlas;
  submitAndWait([&](VkCommandBuffer cb) { blas = buildAccel(cb, tri, VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, 1, 0, s1); });
  HostBuffer inst = createBuffer(2 * 64, VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR);
  auto* v = static_cast<VkAccelerationStructureInstanceKHR*>(inst.mapped);
  for (uint32_t i = 0; i < 2; ++i) {
    v[i] = {};
    v[i].transform.matrix[0][0] = v[i].transform.matrix[1][1] = v[i].transform.matrix[2][2] = 1.0f;
    v[i].transform.matrix[0][3] = 10.0f * float(i);
    v[i].instanceCustomIndex = 49 + i;
    v[i].mask = 0xFF;
    v[i].accelerationStructureReference = blas.address;
  }
  VkAccelerationStructureGeometryKHR top{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
  top.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
  top.geometry.instances = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR};
  top.geometry.instances.data.deviceAddress = inst.address;
  submitAndWait([&](VkCommandBuffer cb) { tlas = buildAccel(cb, top, VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, 2, 0, s2); });
  destroy(inst);

  VkDescriptorSetLayoutBinding bindings[2] = {
      {0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_RAYGEN_BIT_KHR},
      {1, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1, VK_SHADER_STAGE_RAYGEN_BIT_KHR}};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  dslci.bindingCount = 2;
  dslci.pBindings = bindings;
  VkDescriptorSetLayout dsl;
  ASSERT_EQ(vkCreateDescriptorSetLayout(device, &dslci, nullptr, &dsl), VK_SUCCESS);
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  plci.setLayoutCount = 1;
  plci.pSetLayouts = &dsl;
  VkPipelineLayout layout;
  ASSERT_EQ(vkCreatePipelineLayout(device, &plci, nullptr, &layout), VK_SUCCESS);
  const auto G = VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR;
  VkPipeline pipeline = createPipeline(layout,
                                       {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, compile(kRaygen, VK_SHADER_STAGE_RAYGEN_BIT_KHR)},
                                        {VK_SHADER_STAGE_MISS_BIT_KHR, compile(kMiss, VK_SHADER_STAGE_MISS_BIT_KHR)},
                                        {VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, compile(kClosestHit, VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR)}},
                                       {group(G, 0), group(G, 1),
                                        group(VK_RAY_TRACING_SHADER_GROUP_TYPE_TRIANGLES_HIT_GROUP_KHR, VK_SHADER_UNUSED_KHR, 2)});
  ASSERT_NE(pipeline, VK_NULL_HANDLE) << "see stderr for the lowering's message";

  const uint32_t hs = rtProps.shaderGroupHandleSize, base = rtProps.shaderGroupBaseAlignment;
  std::vector<uint8_t> handles(3 * hs);
  ASSERT_EQ(vkGetRayTracingShaderGroupHandlesKHR(device, pipeline, 0, 3, handles.size(), handles.data()), VK_SUCCESS);
  HostBuffer sbt = createBuffer(4 * base, VK_BUFFER_USAGE_SHADER_BINDING_TABLE_BIT_KHR);
  const VkDeviceAddress start = (sbt.address + base - 1) / base * base;
  auto* bytes = static_cast<uint8_t*>(sbt.mapped) + (start - sbt.address);
  for (uint32_t g = 0; g < 3; ++g) std::memcpy(bytes + g * base, &handles[g * hs], hs);

  constexpr uint32_t kRays = 3;
  HostBuffer out = createBuffer(kRays * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}, {VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1}};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dpci.maxSets = 1;
  dpci.poolSizeCount = 2;
  dpci.pPoolSizes = sizes;
  VkDescriptorPool dpool;
  ASSERT_EQ(vkCreateDescriptorPool(device, &dpci, nullptr, &dpool), VK_SUCCESS);
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  dsai.descriptorPool = dpool;
  dsai.descriptorSetCount = 1;
  dsai.pSetLayouts = &dsl;
  VkDescriptorSet set;
  ASSERT_EQ(vkAllocateDescriptorSets(device, &dsai, &set), VK_SUCCESS);
  VkDescriptorBufferInfo dbi{out.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSetAccelerationStructureKHR was{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_ACCELERATION_STRUCTURE_KHR};
  was.accelerationStructureCount = 1;
  was.pAccelerationStructures = &tlas.as;
  VkWriteDescriptorSet w[2] = {{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, &was}};
  w[0].dstSet = set;
  w[0].descriptorCount = 1;
  w[0].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  w[0].pBufferInfo = &dbi;
  w[1].dstSet = set;
  w[1].dstBinding = 1;
  w[1].descriptorCount = 1;
  w[1].descriptorType = VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
  vkUpdateDescriptorSets(device, 2, w, 0, nullptr);

  submitAndWait([&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, layout, 0, 1, &set, 0, nullptr);
    const VkStridedDeviceAddressRegionKHR rgen{start, hs, hs}, miss{start + base, hs, hs}, hit{start + 2 * base, hs, hs}, none{};
    vkCmdTraceRaysKHR(cb, &rgen, &miss, &hit, &none, kRays, 1, 1);
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
  });
  const auto* o = static_cast<const uint32_t*>(out.mapped);
  // Ray 0 hits instance 0 (49), ray 1 at x = 5 misses, ray 2 at x = 10 hits instance 1 (50).
  const uint32_t kind[3] = {1, 2, 1}, custom[3] = {49, 0, 50}, executed[3] = {1049, 7, 1050};
  for (uint32_t i = 0; i < kRays; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(o[4 * i], kind[i]) << "1 hit, 2 miss";
    EXPECT_EQ(o[4 * i + 1], custom[i]);
    EXPECT_EQ(o[4 * i + 2], 0u) << "the trace ran no closest-hit or miss";
    EXPECT_EQ(o[4 * i + 3], executed[i]) << "what the execute ran";
  }

  destroy(out);
  destroy(sbt);
  vkDestroyDescriptorPool(device, dpool, nullptr);
  vkDestroyPipeline(device, pipeline, nullptr);
  vkDestroyPipelineLayout(device, layout, nullptr);
  vkDestroyDescriptorSetLayout(device, dsl, nullptr);
  destroyAccel(tlas);
  destroyAccel(blas);
  destroy(s1);
  destroy(s2);
  destroy(vb);
}

}  // namespace
}  // namespace serlayer::test
