// Test that pipeline layouts are widened for the DispatchInfo address and that a ray tracing pipeline
// without SER goes through the layer unchanged and traces.
#include "runtime_fixture.h"

namespace serlayer::test {
namespace {

using RuntimePipelines = RuntimeTest;
using GetLayoutInfo = VkResult(VKAPI_PTR*)(VkDevice, VkPipelineLayout, uint32_t*, VkShaderStageFlags*, VkBool32*);

constexpr VkShaderStageFlags kRt = VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_ANY_HIT_BIT_KHR |
                                   VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR | VK_SHADER_STAGE_MISS_BIT_KHR |
                                   VK_SHADER_STAGE_INTERSECTION_BIT_KHR | VK_SHADER_STAGE_CALLABLE_BIT_KHR;

VkPipelineLayout makeLayout(VkDevice device, std::vector<VkPushConstantRange> ranges,
                            VkDescriptorSetLayout set = VK_NULL_HANDLE) {
  VkPipelineLayoutCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  ci.pushConstantRangeCount = uint32_t(ranges.size());
  ci.pPushConstantRanges = ranges.data();
  ci.setLayoutCount = set ? 1 : 0;
  ci.pSetLayouts = &set;
  VkPipelineLayout l = VK_NULL_HANDLE;
  EXPECT_EQ(vkCreatePipelineLayout(device, &ci, nullptr, &l), VK_SUCCESS);
  return l;
}

TEST_F(RuntimePipelines, LayoutWidenedForEveryRayTracingStage) {
  auto info = hook<GetLayoutInfo>("vkSerEmulationTestGetLayoutInfo");
  ASSERT_NE(info, nullptr) << "VK_SER_EMULATION_TEST_HOOKS=1 exposes the test hooks";
  VkPhysicalDeviceProperties p;
  vkGetPhysicalDeviceProperties(physical, &p);
  const uint32_t expectedOffset = std::min(p.limits.maxPushConstantsSize, 256u) - 8;

  struct Case { const char* name; std::vector<VkPushConstantRange> ranges; VkShaderStageFlags stages; bool conflict; };
  const std::vector<Case> cases = {
      {"no ranges: one range added", {}, kRt, false},
      {"ranges extended", {{VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_MISS_BIT_KHR, 0, 16},
                           {VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, 16, 16}}, kRt, false},
      {"compute range untouched", {{VK_SHADER_STAGE_COMPUTE_BIT, 0, 4}}, kRt, false},
      {"mixed range extended", {{VK_SHADER_STAGE_COMPUTE_BIT | VK_SHADER_STAGE_RAYGEN_BIT_KHR, 0, 4}},
       kRt | VK_SHADER_STAGE_COMPUTE_BIT, false},
      {"application uses the bytes", {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, expectedOffset - 4, 8}}, kRt, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    VkPipelineLayout layout = makeLayout(device, c.ranges);
    uint32_t offset = 0;
    VkShaderStageFlags stages = 0;
    VkBool32 conflict = VK_FALSE;
    ASSERT_EQ(info(device, layout, &offset, &stages, &conflict), VK_SUCCESS);
    EXPECT_EQ(offset, expectedOffset);
    EXPECT_EQ(stages, c.stages);
    EXPECT_EQ(conflict, c.conflict ? VK_TRUE : VK_FALSE);
    if (!c.conflict) {
      // The widened layout really covers the bytes: validation (below the layer) checks this push
      // (VUID-vkCmdPushConstants-offset-01795/01796).
      const uint32_t value[2] = {1, 2};
      submitAndWait([&](VkCommandBuffer cb) { vkCmdPushConstants(cb, layout, stages, offset, 8, value); });
    }
    vkDestroyPipelineLayout(device, layout, nullptr);
  }
}

TEST_F(RuntimePipelines, NonSerPipelineTracesThroughTheLayer) {
  // Test that a raygen-only pipeline is created untouched and writes launchId * 3 + push constant.
  const std::string rgen = R"(#version 460
#extension GL_EXT_ray_tracing : require
layout(set = 0, binding = 0) buffer Out { uint v[]; };
layout(push_constant) uniform P { uint add; };
void main() { v[gl_LaunchIDEXT.x] = gl_LaunchIDEXT.x * 3u + add; })";
  const std::vector<uint32_t> spirv = compile(rgen, VK_SHADER_STAGE_RAYGEN_BIT_KHR);
  ASSERT_FALSE(spirv.empty());
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  smci.codeSize = spirv.size() * 4;
  smci.pCode = spirv.data();
  VkShaderModule module;
  ASSERT_EQ(vkCreateShaderModule(device, &smci, nullptr, &module), VK_SUCCESS);

  VkDescriptorSetLayout dsl;
  ASSERT_EQ(createOutSetLayout(false, &dsl), VK_SUCCESS);
  VkPipelineLayout layout = makeLayout(device, {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, 0, 4}}, dsl);

  VkPipelineShaderStageCreateInfo stage{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  stage.stage = VK_SHADER_STAGE_RAYGEN_BIT_KHR;
  stage.module = module;
  stage.pName = "main";
  VkRayTracingShaderGroupCreateInfoKHR group{VK_STRUCTURE_TYPE_RAY_TRACING_SHADER_GROUP_CREATE_INFO_KHR};
  group.type = VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR;
  group.generalShader = 0;
  group.closestHitShader = group.anyHitShader = group.intersectionShader = VK_SHADER_UNUSED_KHR;
  VkRayTracingPipelineCreateInfoKHR pci{VK_STRUCTURE_TYPE_RAY_TRACING_PIPELINE_CREATE_INFO_KHR};
  pci.stageCount = 1;
  pci.pStages = &stage;
  pci.groupCount = 1;
  pci.pGroups = &group;
  pci.maxPipelineRayRecursionDepth = 1;
  pci.layout = layout;
  VkPipeline pipeline;
  ASSERT_EQ(vkCreateRayTracingPipelinesKHR(device, VK_NULL_HANDLE, VK_NULL_HANDLE, 1, &pci, nullptr, &pipeline),
            VK_SUCCESS);

  const uint32_t handleSize = rtProps.shaderGroupHandleSize;
  const uint32_t base = rtProps.shaderGroupBaseAlignment;
  Sbt sbt;
  ASSERT_EQ(createSbt(pipeline, 1, handleSize + base, sbt), VK_SUCCESS);
  const VkDeviceAddress rgenAddr = sbt.start;
  constexpr uint32_t kRays = 16;
  HostBuffer out = createBuffer(kRays * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);

  VkDescriptorPool dpool;
  VkDescriptorSet set;
  ASSERT_EQ(allocateOutSet(dsl, out, nullptr, &dpool, &set), VK_SUCCESS);

  submitAndWait([&](VkCommandBuffer cb) {
    const uint32_t add = 7;
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, layout, 0, 1, &set, 0, nullptr);
    // The application's range is widened to cover the layer's bytes, so its stage flags are unchanged.
    vkCmdPushConstants(cb, layout, VK_SHADER_STAGE_RAYGEN_BIT_KHR, 0, 4, &add);
    const VkStridedDeviceAddressRegionKHR rgenRegion{rgenAddr, handleSize, handleSize}, empty{};
    vkCmdTraceRaysKHR(cb, &rgenRegion, &empty, &empty, &empty, kRays, 1, 1);
    hostReadBarrier(cb);
  });
  const auto* v = static_cast<const uint32_t*>(out.mapped);
  for (uint32_t i = 0; i < kRays; ++i) EXPECT_EQ(v[i], i * 3 + 7) << "ray " << i;

  destroyRaygen(sbt, out, dpool, pipeline, layout, dsl);
  vkDestroyShaderModule(device, module, nullptr);
}

}  // namespace
}  // namespace serlayer::test
