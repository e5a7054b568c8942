// Test that a ray generation shader using SER goes through the lowering at pipeline creation and runs
// (the runtime side end to end: lowered modules, capture closest-hit, DispatchInfo, side buffer).
#include <cstring>

#include "runtime_fixture.h"

namespace serlayer::test {
namespace {

using RuntimeSerPipeline = RuntimeTest;

// Record-miss then getters: kind, SBT record index, tMin and tMax come back from the lowered object.
const char* kRecordMiss = R"(#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_shader_invocation_reorder : require
layout(set = 0, binding = 0) buffer Out { uint o[]; };
layout(location = 0) rayPayloadEXT vec4 payload;
hitObjectEXT h;
void main() {
  uint id = gl_LaunchIDEXT.x;
  hitObjectRecordMissEXT(h, 0u, id % 2u, vec3(0.0), 0.25, vec3(0.0, 0.0, 1.0), 5.0 + float(id));
  o[4 * id + 0] = hitObjectIsMissEXT(h) ? 1u : 0u;
  o[4 * id + 1] = hitObjectGetShaderBindingTableRecordIndexEXT(h);
  o[4 * id + 2] = floatBitsToUint(hitObjectGetRayTMinEXT(h));
  o[4 * id + 3] = floatBitsToUint(hitObjectGetRayTMaxEXT(h));
})";

TEST_F(RuntimeSerPipeline, RecordMissGettersAfterLowering) {
  VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_RAYGEN_BIT_KHR};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  dslci.bindingCount = 1;
  dslci.pBindings = &b;
  VkDescriptorSetLayout dsl;
  ASSERT_EQ(vkCreateDescriptorSetLayout(device, &dslci, nullptr, &dsl), VK_SUCCESS);
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  plci.setLayoutCount = 1;
  plci.pSetLayouts = &dsl;
  VkPipelineLayout layout;
  ASSERT_EQ(vkCreatePipelineLayout(device, &plci, nullptr, &layout), VK_SUCCESS);
  const std::vector<uint32_t> rgen = compile(kRecordMiss, VK_SHADER_STAGE_RAYGEN_BIT_KHR);
  ASSERT_FALSE(rgen.empty());
  VkPipeline pipeline = createPipeline(layout, {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, rgen}},
                                       {group(VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR, 0)});
  ASSERT_NE(pipeline, VK_NULL_HANDLE) << "see stderr for the lowering's message";
  // The application may destroy the pipeline's layout once the pipeline exists; it records with an
  // identical one. The layer's push must not depend on the destroyed handle.
  vkDestroyPipelineLayout(device, layout, nullptr);
  ASSERT_EQ(vkCreatePipelineLayout(device, &plci, nullptr, &layout), VK_SUCCESS);

  constexpr uint32_t kRays = 8;
  HostBuffer out = createBuffer(kRays * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dpci.maxSets = 1;
  dpci.poolSizeCount = 1;
  dpci.pPoolSizes = &ps;
  VkDescriptorPool dpool;
  ASSERT_EQ(vkCreateDescriptorPool(device, &dpci, nullptr, &dpool), VK_SUCCESS);
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  dsai.descriptorPool = dpool;
  dsai.descriptorSetCount = 1;
  dsai.pSetLayouts = &dsl;
  VkDescriptorSet set;
  ASSERT_EQ(vkAllocateDescriptorSets(device, &dsai, &set), VK_SUCCESS);
  VkDescriptorBufferInfo dbi{out.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstSet = set;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  w.pBufferInfo = &dbi;
  vkUpdateDescriptorSets(device, 1, &w, 0, nullptr);

  const uint32_t hs = rtProps.shaderGroupHandleSize, base = rtProps.shaderGroupBaseAlignment;
  HostBuffer sbt = createBuffer(hs + base, VK_BUFFER_USAGE_SHADER_BINDING_TABLE_BIT_KHR);
  const VkDeviceAddress start = (sbt.address + base - 1) / base * base;
  ASSERT_EQ(vkGetRayTracingShaderGroupHandlesKHR(device, pipeline, 0, 1, hs, static_cast<char*>(sbt.mapped) + (start - sbt.address)),
            VK_SUCCESS);
  submitAndWait([&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, layout, 0, 1, &set, 0, nullptr);
    const VkStridedDeviceAddressRegionKHR rgenRegion{start, hs, hs}, none{};
    vkCmdTraceRaysKHR(cb, &rgenRegion, &none, &none, &none, kRays, 1, 1);
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
  });
  const auto* o = static_cast<const uint32_t*>(out.mapped);
  for (uint32_t i = 0; i < kRays; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(o[4 * i], 1u) << "is miss";
    EXPECT_EQ(o[4 * i + 1], i % 2) << "SBT record index = the miss index";
    float tmin, tmax;
    std::memcpy(&tmin, &o[4 * i + 2], 4);
    std::memcpy(&tmax, &o[4 * i + 3], 4);
    EXPECT_EQ(tmin, 0.25f);
    EXPECT_EQ(tmax, 5.0f + float(i));
  }
  destroy(sbt);
  destroy(out);
  vkDestroyDescriptorPool(device, dpool, nullptr);
  vkDestroyPipeline(device, pipeline, nullptr);
  vkDestroyPipelineLayout(device, layout, nullptr);
  vkDestroyDescriptorSetLayout(device, dsl, nullptr);
}

}  // namespace
}  // namespace serlayer::test
