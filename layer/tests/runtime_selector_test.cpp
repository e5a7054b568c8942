// Test the selector TLAS geometry (DESIGN.md "Selector TLAS"): the execute ray for cell c reaches
// instance c and SBT record c / 2, on the triangle BLAS for even cells and the AABB BLAS for odd ones.
// The selector is built by the layer for a dispatch of a pipeline registered as lowered; an ordinary
// pipeline then traces the DESIGN.md execute rays into it.
#include <cstring>

#include "runtime_fixture.h"

namespace serlayer::test {
namespace {

using MarkLowered = VkResult(VKAPI_PTR*)(VkDevice, VkPipeline, VkPipelineLayout, uint32_t, const uint32_t*, uint32_t,
                                         VkBool32);
using GetSelector = VkResult(VKAPI_PTR*)(VkDevice, VkAccelerationStructureKHR*, uint32_t*);

constexpr uint32_t kRecords = 64;  // the minimum selector size

const char* kRaygen = R"(#version 460
#extension GL_EXT_ray_tracing : require
layout(set = 0, binding = 0) buffer Out { uint o[]; };
layout(set = 0, binding = 1) uniform accelerationStructureEXT selector;
layout(push_constant) uniform P { uint parity; };
layout(location = 0) rayPayloadEXT uvec2 payload;
void main() {
  uint c = 2u * gl_LaunchIDEXT.x + parity;
  vec3 origin = vec3(4.0 * float(c % 1024u), 4.0 * float(c / 1024u), -1.0);
  payload = uvec2(0xFFFFFFFFu);
  traceRayEXT(selector, gl_RayFlagsOpaqueEXT, 0xFFu, 0u, 0u, 0u, origin, 0.5, vec3(0.0, 0.0, 1.0), 1.5, 0);
  o[2u * c] = payload.x;
  o[2u * c + 1u] = payload.y;
})";

// Which record ran (its shader record data), instance and hit kind, and t (1.0 expected).
const char* kClosestHit = R"(#version 460
#extension GL_EXT_ray_tracing : require
layout(location = 0) rayPayloadInEXT uvec2 payload;
layout(shaderRecordEXT, std430) buffer Record { uint index; };
void main() {
  payload = uvec2(index, uint(gl_InstanceID) | (gl_HitKindEXT << 16) | (gl_HitTEXT == 1.0 ? 0x80000000u : 0u));
})";

const char* kIntersection = R"(#version 460
#extension GL_EXT_ray_tracing : require
void main() { reportIntersectionEXT(1.0, 7u); })";

const char* kMiss = R"(#version 460
#extension GL_EXT_ray_tracing : require
layout(location = 0) rayPayloadInEXT uvec2 payload;
void main() { payload = uvec2(0xEEEEEEEEu); })";

const char* kNothing = R"(#version 460
#extension GL_EXT_ray_tracing : require
void main() {})";

using RuntimeSelector = RuntimeTest;

TEST_F(RuntimeSelector, ExecuteRayReachesInstanceAndRecord) {
  auto markLowered = hook<MarkLowered>("vkSerEmulationTestMarkLowered");
  auto getSelector = hook<GetSelector>("vkSerEmulationTestGetSelector");
  ASSERT_TRUE(markLowered && getSelector) << "VK_SER_EMULATION_TEST_HOOKS=1 exposes the test hooks";
  const uint32_t hs = rtProps.shaderGroupHandleSize, base = rtProps.shaderGroupBaseAlignment,
                 ha = rtProps.shaderGroupHandleAlignment;

  // 1. A dispatch of a "lowered" pipeline makes the layer build the selector at submit.
  VkPipelineLayoutCreateInfo empty{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  VkPipelineLayout emptyLayout;
  ASSERT_EQ(vkCreatePipelineLayout(device, &empty, nullptr, &emptyLayout), VK_SUCCESS);
  VkPipeline trigger = createRaygenPipeline(emptyLayout, compile(kNothing, VK_SHADER_STAGE_RAYGEN_BIT_KHR));
  ASSERT_EQ(markLowered(device, trigger, emptyLayout, 0, nullptr, 0, VK_FALSE), VK_SUCCESS);
  Sbt triggerSbt;
  createSbt(trigger, 1, hs + base, triggerSbt);
  const VkDeviceAddress triggerStart = triggerSbt.start;
  submitAndWait([&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, trigger);
    const VkStridedDeviceAddressRegionKHR rgen{triggerStart, hs, hs}, none{};
    vkCmdTraceRaysKHR(cb, &rgen, &none, &none, &none, 1, 1, 1);
  });
  VkAccelerationStructureKHR selector;
  uint32_t records;
  ASSERT_EQ(getSelector(device, &selector, &records), VK_SUCCESS);
  ASSERT_NE(selector, VK_NULL_HANDLE);
  ASSERT_EQ(records, kRecords);

  // 2. An ordinary pipeline: raygen, miss, a triangle hit group and a procedural one.
  VkDescriptorSetLayout dsl;
  ASSERT_EQ(createOutSetLayout(true, &dsl), VK_SUCCESS);
  VkPipelineLayout layout;
  ASSERT_EQ(createPipelineLayout(dsl, {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, 0, 4}}, &layout), VK_SUCCESS);
  const auto G = VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR;
  VkPipeline pipeline = createPipeline(
      layout,
      {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, compile(kRaygen, VK_SHADER_STAGE_RAYGEN_BIT_KHR)},
       {VK_SHADER_STAGE_MISS_BIT_KHR, compile(kMiss, VK_SHADER_STAGE_MISS_BIT_KHR)},
       {VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, compile(kClosestHit, VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR)},
       {VK_SHADER_STAGE_INTERSECTION_BIT_KHR, compile(kIntersection, VK_SHADER_STAGE_INTERSECTION_BIT_KHR)}},
      {group(G, 0), group(G, 1),
       group(VK_RAY_TRACING_SHADER_GROUP_TYPE_TRIANGLES_HIT_GROUP_KHR, VK_SHADER_UNUSED_KHR, 2),
       group(VK_RAY_TRACING_SHADER_GROUP_TYPE_PROCEDURAL_HIT_GROUP_KHR, VK_SHADER_UNUSED_KHR, 2, 3)});
  ASSERT_NE(pipeline, VK_NULL_HANDLE);
  std::vector<uint8_t> handles(4 * hs);
  ASSERT_EQ(vkGetRayTracingShaderGroupHandlesKHR(device, pipeline, 0, 4, handles.size(), handles.data()), VK_SUCCESS);

  // SBT: raygen | miss | 64 triangle-group records | 64 procedural-group records; record i holds i.
  const uint32_t stride = (hs + 4 + ha - 1) / ha * ha;
  const VkDeviceSize hitBytes = (VkDeviceSize(kRecords) * stride + base - 1) / base * base;
  HostBuffer sbt = createBuffer(3 * base + 2 * hitBytes, VK_BUFFER_USAGE_SHADER_BINDING_TABLE_BIT_KHR);
  const VkDeviceAddress start = (sbt.address + base - 1) / base * base;
  auto* bytes = static_cast<uint8_t*>(sbt.mapped) + (start - sbt.address);
  std::memcpy(bytes, &handles[0], hs);
  std::memcpy(bytes + base, &handles[hs], hs);
  for (uint32_t kind = 0; kind < 2; ++kind)
    for (uint32_t i = 0; i < kRecords; ++i) {
      uint8_t* rec = bytes + 2 * base + kind * hitBytes + i * stride;
      std::memcpy(rec, &handles[(2 + kind) * hs], hs);
      std::memcpy(rec + hs, &i, 4);
    }

  HostBuffer out = createBuffer(4 * kRecords * 2 * 2, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  std::memset(out.mapped, 0, out.size);
  VkDescriptorPool dpool;
  VkDescriptorSet set;
  ASSERT_EQ(allocateOutSet(dsl, out, &selector, &dpool, &set), VK_SUCCESS);

  submitAndWait([&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, layout, 0, 1, &set, 0, nullptr);
    const VkStridedDeviceAddressRegionKHR rgen{start, hs, hs}, miss{start + base, hs, hs}, none{};
    for (uint32_t parity = 0; parity < 2; ++parity) {
      // Even cells (triangles) against the triangle records, odd cells (AABBs) against the procedural ones.
      const VkStridedDeviceAddressRegionKHR hit{start + 2 * base + parity * hitBytes, stride, VkDeviceSize(kRecords) * stride};
      vkCmdPushConstants(cb, layout, VK_SHADER_STAGE_RAYGEN_BIT_KHR, 0, 4, &parity);
      vkCmdTraceRaysKHR(cb, &rgen, &miss, &hit, &none, kRecords, 1, 1);
    }
    hostReadBarrier(cb);
  });
  const auto* o = static_cast<const uint32_t*>(out.mapped);
  for (uint32_t c = 0; c < 2 * kRecords; ++c) {
    SCOPED_TRACE(c);
    EXPECT_EQ(o[2 * c], c / 2) << "SBT record";
    // The facing of the selector triangle does not matter (facing culling is off and the executed shader
    // sees the object's hit kind); the AABB gives the intersection's 7. t = 1 for both.
    EXPECT_EQ(o[2 * c + 1] & 0x8000FFFFu, c | 0x80000000u) << "instance, t";
    const uint32_t hitKind = (o[2 * c + 1] >> 16) & 0x7FFF;
    if (c % 2) EXPECT_EQ(hitKind, 7u);
    else EXPECT_TRUE(hitKind == 0xFE || hitKind == 0xFF) << hitKind;
  }

  destroy(sbt);
  destroyRaygen(triggerSbt, out, dpool, pipeline, layout, dsl);
  vkDestroyPipeline(device, trigger, nullptr);
  vkDestroyPipelineLayout(device, emptyLayout, nullptr);
}

}  // namespace
}  // namespace serlayer::test
