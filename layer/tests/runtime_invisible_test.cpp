// Issue 26 item 2, invisible to what does not use SER: on a device with SER enabled and the validation layer below
// the emulation layer (the fixture), an application's own pipeline layouts reach the driver as they are. Ray
// tracing with disjoint per-stage push-constant ranges and compute using every push-constant byte give their
// results with no validation error (the old widening made VUID-vkCmdPushConstants-offset-01796 fire), and an SER
// pipeline may use every push-constant byte too (the emulation's address is in a descriptor set of its own).
#include "runtime_fixture.h"

namespace serlayer::test {
namespace {

using LayerCommands = VkResult(VKAPI_PTR*)(VkDevice, VkCommandBuffer, uint32_t*);

class Invisible : public RuntimeTest {
 protected:
  void run(bool withSer);
};

// Raygen's range is [0, 16), miss's [16, 32): disjoint, one stage each.
const char* kRaygen = R"(#version 460
#extension GL_EXT_ray_tracing : require
layout(set = 0, binding = 0) buffer Out { uint o[]; };
layout(set = 0, binding = 1) uniform accelerationStructureEXT tlas;
layout(push_constant) uniform P { uint add; };
layout(location = 0) rayPayloadEXT uint payload;
void main() {
  uint id = gl_LaunchIDEXT.x;
  payload = 0u;
  traceRayEXT(tlas, gl_RayFlagsOpaqueEXT, 0xFFu, 0u, 0u, 0u, vec3(0.0, 0.0, -1.0), 0.0, vec3(0.0, 0.0, -1.0), 10.0, 0);
  o[2u * id] = add + id;
  o[2u * id + 1u] = payload;
})";
const char* kMiss = R"(#version 460
#extension GL_EXT_ray_tracing : require
layout(push_constant) uniform P { layout(offset = 16) uint times; };
layout(location = 0) rayPayloadInEXT uint payload;
void main() { payload = 10u * times; })";
// Every one of the 256 bytes (the required maximum pushed in full here).
const char* kCompute = R"(#version 460
layout(local_size_x = 64) in;
layout(set = 0, binding = 0) buffer Out { uint o[]; };
layout(push_constant) uniform P { uint c[64]; };
void main() { o[gl_GlobalInvocationID.x] = c[gl_GlobalInvocationID.x] + 1u; })";
// An SER raygen whose push constants end at byte 256 (refused before: the layer took bytes [248, 256)).
const char* kSerRaygen = R"(#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_shader_invocation_reorder : require
layout(set = 0, binding = 0) buffer Out { uint o[]; };
layout(push_constant) uniform P { uint c[64]; };
layout(location = 0) rayPayloadEXT vec4 payload;
hitObjectEXT h;
void main() {
  uint id = gl_LaunchIDEXT.x;
  hitObjectRecordMissEXT(h, 0u, 0u, vec3(0.0), 0.0, vec3(0.0, 0.0, 1.0), float(c[63] + id));
  o[id] = uint(hitObjectGetRayTMaxEXT(h)) + c[0];
})";

constexpr uint32_t kRays = 8;

// withSer: an SER pipeline using every push-constant byte traces first, in the same command buffer.
void Invisible::run(bool withSer) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical, &props);
  const uint32_t pushBytes = std::min(props.limits.maxPushConstantsSize, 256u);
  ASSERT_EQ(pushBytes, 256u) << "the shaders assume 256 bytes of push constants";

  // Non-SER ray tracing: raygen + miss with disjoint ranges.
  Accel blas = buildTriangleBlas();
  const VkAccelerationStructureInstanceKHR inst[1] = {identityInstance(blas.address, 0)};
  Accel tlas = buildTlas(inst);
  VkDescriptorSetLayout dsl;
  ASSERT_EQ(createOutSetLayout(true, &dsl), VK_SUCCESS);
  VkPipelineLayout rtLayout;
  ASSERT_EQ(createPipelineLayout(dsl, {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, 0, 16}, {VK_SHADER_STAGE_MISS_BIT_KHR, 16, 16}},
                                 &rtLayout),
            VK_SUCCESS);
  const auto G = VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR;
  VkPipeline rt = createPipeline(rtLayout,
                                 {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, compile(kRaygen, VK_SHADER_STAGE_RAYGEN_BIT_KHR)},
                                  {VK_SHADER_STAGE_MISS_BIT_KHR, compile(kMiss, VK_SHADER_STAGE_MISS_BIT_KHR)}},
                                 {group(G, 0), group(G, 1)});
  ASSERT_NE(rt, VK_NULL_HANDLE);
  HostBuffer rtOut = createBuffer(kRays * 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  VkDescriptorPool rtPool;
  VkDescriptorSet rtSet;
  ASSERT_EQ(allocateOutSet(dsl, rtOut, &tlas.as, &rtPool, &rtSet), VK_SUCCESS);
  const uint32_t hs = rtProps.shaderGroupHandleSize, base = rtProps.shaderGroupBaseAlignment;
  Sbt rtSbt;
  ASSERT_EQ(createSbt(rt, 2, 2 * base + hs, rtSbt), VK_SUCCESS);

  // Compute with one range of every byte.
  const VkDescriptorSetLayoutBinding cb0{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  dslci.bindingCount = 1;
  dslci.pBindings = &cb0;
  VkDescriptorSetLayout cdsl;
  ASSERT_EQ(vkCreateDescriptorSetLayout(device, &dslci, nullptr, &cdsl), VK_SUCCESS);
  VkPipelineLayout cLayout;
  ASSERT_EQ(createPipelineLayout(cdsl, {{VK_SHADER_STAGE_COMPUTE_BIT, 0, pushBytes}}, &cLayout), VK_SUCCESS);
  const std::vector<uint32_t> cs = compile(kCompute, VK_SHADER_STAGE_COMPUTE_BIT);
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  smci.codeSize = cs.size() * 4;
  smci.pCode = cs.data();
  VkShaderModule cm;
  ASSERT_EQ(vkCreateShaderModule(device, &smci, nullptr, &cm), VK_SUCCESS);
  VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, cm, "main"};
  cpci.layout = cLayout;
  VkPipeline comp;
  ASSERT_EQ(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &cpci, nullptr, &comp), VK_SUCCESS);
  vkDestroyShaderModule(device, cm, nullptr);
  HostBuffer cOut = createBuffer(64 * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dpci.maxSets = 2;
  dpci.poolSizeCount = 1;
  dpci.pPoolSizes = &size;
  VkDescriptorPool cPool;
  ASSERT_EQ(vkCreateDescriptorPool(device, &dpci, nullptr, &cPool), VK_SUCCESS);
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  ai.descriptorPool = cPool;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &cdsl;
  VkDescriptorSet cSet;
  ASSERT_EQ(vkAllocateDescriptorSets(device, &ai, &cSet), VK_SUCCESS);
  const VkDescriptorBufferInfo cbi{cOut.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstSet = cSet;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  w.pBufferInfo = &cbi;
  vkUpdateDescriptorSets(device, 1, &w, 0, nullptr);

  // An SER pipeline with a range of every byte, traced in the same command buffer.
  VkDescriptorSetLayout sdsl;
  ASSERT_EQ(createOutSetLayout(false, &sdsl), VK_SUCCESS);
  VkPipelineLayout sLayout;
  ASSERT_EQ(createPipelineLayout(sdsl, {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, 0, pushBytes}}, &sLayout), VK_SUCCESS);
  VkPipeline ser = VK_NULL_HANDLE;
  HostBuffer sOut = createBuffer(kRays * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  VkDescriptorPool sPool;
  VkDescriptorSet sSet;
  ASSERT_EQ(allocateOutSet(sdsl, sOut, nullptr, &sPool, &sSet), VK_SUCCESS);
  Sbt sSbt;
  if (withSer) {
    ser = createRaygenPipeline(sLayout, compile(kSerRaygen, VK_SHADER_STAGE_RAYGEN_BIT_KHR));
    ASSERT_NE(ser, VK_NULL_HANDLE) << "an SER pipeline using every push-constant byte was refused";
    ASSERT_EQ(createSbt(ser, 1, base + hs, sSbt), VK_SUCCESS);
  }

  auto layerCommands = hook<LayerCommands>("vkSerEmulationTestLayerCommands");
  ASSERT_NE(layerCommands, nullptr) << "VK_SER_EMULATION_TEST_HOOKS=1 exposes the test hooks";
  uint32_t pc[64];
  for (uint32_t i = 0; i < 64; ++i) pc[i] = 100 + i;
  uint32_t afterSer = 0, atEnd = 0;
  submitAndWait([&](VkCommandBuffer cb) {
    // The SER trace first: what it binds must not disturb what the application binds and pushes next.
    const VkStridedDeviceAddressRegionKHR none{};
    if (withSer) {
      vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, ser);
      vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, sLayout, 0, 1, &sSet, 0, nullptr);
      vkCmdPushConstants(cb, sLayout, VK_SHADER_STAGE_RAYGEN_BIT_KHR, 0, pushBytes, pc);
      const VkStridedDeviceAddressRegionKHR sRgen{sSbt.start, hs, hs};
      vkCmdTraceRaysKHR(cb, &sRgen, &none, &none, &none, kRays, 1, 1);
    }
    layerCommands(device, cb, &afterSer);

    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, rt);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, rtLayout, 0, 1, &rtSet, 0, nullptr);
    const uint32_t add = 7, times = 9;
    vkCmdPushConstants(cb, rtLayout, VK_SHADER_STAGE_RAYGEN_BIT_KHR, 0, 4, &add);
    vkCmdPushConstants(cb, rtLayout, VK_SHADER_STAGE_MISS_BIT_KHR, 16, 4, &times);  // 01796 under a widened layout
    const VkStridedDeviceAddressRegionKHR rgen{rtSbt.start, hs, hs}, miss{rtSbt.start + base, hs, hs};
    vkCmdTraceRaysKHR(cb, &rgen, &miss, &none, &none, kRays, 1, 1);

    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, comp);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, cLayout, 0, 1, &cSet, 0, nullptr);
    vkCmdPushConstants(cb, cLayout, VK_SHADER_STAGE_COMPUTE_BIT, 0, pushBytes, pc);  // 01796 with the added range
    vkCmdDispatch(cb, 1, 1, 1);
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                         nullptr);
    hostReadBarrier(cb);
    layerCommands(device, cb, &atEnd);
  });
  // The layer's barrier and set bind come before its own (lowered) trace only: none around the application's.
  EXPECT_EQ(afterSer, withSer ? 2u : 0u);
  EXPECT_EQ(atEnd, afterSer) << "the layer recorded commands around traces and dispatches it does not lower";
  const auto* r = static_cast<const uint32_t*>(rtOut.mapped);
  const auto* c = static_cast<const uint32_t*>(cOut.mapped);
  const auto* s = static_cast<const uint32_t*>(sOut.mapped);
  for (uint32_t i = 0; i < kRays; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(r[2 * i], 7 + i) << "raygen's push constant";
    EXPECT_EQ(r[2 * i + 1], 90u) << "miss's push constant, through its own range";
    if (withSer) {
      EXPECT_EQ(s[i], 163 + i + 100) << "the SER raygen's first and last push-constant words";
    }
  }
  for (uint32_t i = 0; i < 64; ++i) EXPECT_EQ(c[i], 101 + i) << "compute word " << i;

  if (withSer) destroy(sSbt.buffer);
  destroy(sOut);
  vkDestroyDescriptorPool(device, sPool, nullptr);
  vkDestroyPipeline(device, ser, nullptr);
  vkDestroyPipelineLayout(device, sLayout, nullptr);
  vkDestroyDescriptorSetLayout(device, sdsl, nullptr);
  destroy(cOut);
  vkDestroyDescriptorPool(device, cPool, nullptr);
  vkDestroyPipeline(device, comp, nullptr);
  vkDestroyPipelineLayout(device, cLayout, nullptr);
  vkDestroyDescriptorSetLayout(device, cdsl, nullptr);
  destroyRaygen(rtSbt, rtOut, rtPool, rt, rtLayout, dsl);
  destroyAccel(tlas);
  destroyAccel(blas);
}

// The application's own ray tracing (disjoint per-stage ranges) and compute (every byte) on a device with SER.
TEST_F(Invisible, NonSerPushConstantsAndResultsAreTheApplications) { run(false); }

// The same after an SER pipeline whose push constants use every byte traced in that command buffer: the layer's
// set bound for it disturbs none of the application's bindings.
TEST_F(Invisible, SerPipelineMayUseEveryPushConstantByte) { run(true); }

}  // namespace
}  // namespace serlayer::test
