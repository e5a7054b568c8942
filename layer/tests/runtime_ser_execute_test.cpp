// Test a hit-object trace and execute through the whole emulation: lowering, capture closest-hit and
// miss, the TLAS instance copy (SBT record of the hit), and the selector for the execute.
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
  Accel blas = buildTriangleBlas();
  const VkAccelerationStructureInstanceKHR instances[2] = {identityInstance(blas.address, 49, 0.0f),
                                                           identityInstance(blas.address, 50, 10.0f)};
  Accel tlas = buildTlas(instances);

  VkDescriptorSetLayout dsl;
  ASSERT_EQ(createOutSetLayout(true, &dsl), VK_SUCCESS);
  VkPipelineLayout layout;
  ASSERT_EQ(createPipelineLayout(dsl, {}, &layout), VK_SUCCESS);
  const auto G = VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR;
  VkPipeline pipeline = createPipeline(layout,
                                       {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, compile(kRaygen, VK_SHADER_STAGE_RAYGEN_BIT_KHR)},
                                        {VK_SHADER_STAGE_MISS_BIT_KHR, compile(kMiss, VK_SHADER_STAGE_MISS_BIT_KHR)},
                                        {VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, compile(kClosestHit, VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR)}},
                                       {group(G, 0), group(G, 1),
                                        group(VK_RAY_TRACING_SHADER_GROUP_TYPE_TRIANGLES_HIT_GROUP_KHR, VK_SHADER_UNUSED_KHR, 2)});
  ASSERT_NE(pipeline, VK_NULL_HANDLE) << "see stderr for the lowering's message";

  const uint32_t hs = rtProps.shaderGroupHandleSize, base = rtProps.shaderGroupBaseAlignment;
  Sbt sbt;
  ASSERT_EQ(createSbt(pipeline, 3, 4 * base, sbt), VK_SUCCESS);
  const VkDeviceAddress start = sbt.start;

  constexpr uint32_t kRays = 3;
  HostBuffer out = createBuffer(kRays * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  VkDescriptorPool dpool;
  VkDescriptorSet set;
  ASSERT_EQ(allocateOutSet(dsl, out, &tlas.as, &dpool, &set), VK_SUCCESS);

  submitAndWait([&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, layout, 0, 1, &set, 0, nullptr);
    const VkStridedDeviceAddressRegionKHR rgen{start, hs, hs}, miss{start + base, hs, hs}, hit{start + 2 * base, hs, hs}, none{};
    vkCmdTraceRaysKHR(cb, &rgen, &miss, &hit, &none, kRays, 1, 1);
    hostReadBarrier(cb);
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

  destroyRaygen(sbt, out, dpool, pipeline, layout, dsl);
  destroyAccel(tlas);
  destroyAccel(blas);
}

}  // namespace
}  // namespace serlayer::test
