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
  VkDescriptorSetLayout dsl;
  ASSERT_EQ(createOutSetLayout(false, &dsl), VK_SUCCESS);
  VkPipelineLayout layout;
  ASSERT_EQ(createPipelineLayout(dsl, {}, &layout), VK_SUCCESS);
  const std::vector<uint32_t> rgen = compile(kRecordMiss, VK_SHADER_STAGE_RAYGEN_BIT_KHR);
  ASSERT_FALSE(rgen.empty());
  VkPipeline pipeline = createRaygenPipeline(layout, rgen);
  ASSERT_NE(pipeline, VK_NULL_HANDLE) << "see stderr for the lowering's message";
  // The application may destroy the pipeline's layout once the pipeline exists; it records with an
  // identical one. The layer's push must not depend on the destroyed handle.
  vkDestroyPipelineLayout(device, layout, nullptr);
  ASSERT_EQ(createPipelineLayout(dsl, {}, &layout), VK_SUCCESS);

  constexpr uint32_t kRays = 8;
  HostBuffer out = createBuffer(kRays * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  VkDescriptorPool dpool;
  VkDescriptorSet set;
  ASSERT_EQ(allocateOutSet(dsl, out, nullptr, &dpool, &set), VK_SUCCESS);

  const uint32_t hs = rtProps.shaderGroupHandleSize, base = rtProps.shaderGroupBaseAlignment;
  Sbt sbt;
  ASSERT_EQ(createSbt(pipeline, 1, hs + base, sbt), VK_SUCCESS);
  const VkDeviceAddress start = sbt.start;
  submitAndWait([&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, layout, 0, 1, &set, 0, nullptr);
    const VkStridedDeviceAddressRegionKHR rgenRegion{start, hs, hs}, none{};
    vkCmdTraceRaysKHR(cb, &rgenRegion, &none, &none, &none, kRays, 1, 1);
    hostReadBarrier(cb);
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
  destroyRaygen(sbt, out, dpool, pipeline, layout, dsl);
}

}  // namespace
}  // namespace serlayer::test
