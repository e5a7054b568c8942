// Test the trace-rays path of a lowered pipeline (DESIGN.md "What the shaders read"): the address in the layer's set,
// the DispatchInfo words written at record and at submit, the zeroed mode array, and the selector TLAS.
// The pipeline is an ordinary one registered as lowered through a test hook, so this runs without the
// lowering; its raygen reads what a lowered shader would read and writes it out.
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "runtime_fixture.h"

namespace serlayer::test {
namespace {

using MarkLowered = VkResult(VKAPI_PTR*)(VkDevice, VkPipeline, VkPipelineLayout, uint32_t, const uint32_t*, uint32_t,
                                         VkBool32);
using GetSelector = VkResult(VKAPI_PTR*)(VkDevice, VkAccelerationStructureKHR*, uint32_t*);

constexpr uint32_t kRays = 16;

// The DispatchInfo header (words 0..23) to o[0..23]; AS entry e of its table (the descriptor entry, then
// the TLAS list) to o[24 + 8 e], for the first 64; instance 1's custom index, read through entry 0's
// instance copy, to o[600]; per ray its mode word to o[640 + ray], which it then dirties so that the next
// dispatch's fill must clear it.
const char* kReadDispatchInfo = R"(#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require
layout(buffer_reference, std430, buffer_reference_align = 4) buffer Words { uint w[]; };
layout(set = 1, binding = 0) uniform SerDispatch { uvec2 info; };  // the layer's set (DESIGN.md)
layout(set = 0, binding = 0) buffer Out { uint o[]; };
layout(set = 0, binding = 1) uniform accelerationStructureEXT tlas;
void main() {
  uint id = gl_LaunchIDEXT.x;
  Words d = Words(info);
  if (id == 0) {
    for (uint i = 0; i < 24; ++i) o[i] = d.w[i];
    Words table = Words(uvec2(d.w[21], d.w[22]));
    for (uint i = 0; i < 8 * min(1 + d.w[20], 64); ++i) o[24 + i] = table.w[i];
    Words copy = Words(uvec2(table.w[2], table.w[3]));
    o[600] = copy.w[16 + 12] & 0xFFFFFFu;
  }
  Words side = Words(uvec2(d.w[0], d.w[1]));
  o[640 + id] = side.w[id];
  side.w[id] = 0xDEADu;
})";

class RuntimeDispatch : public RuntimeTest {
 protected:
  void SetUp() override {
    RuntimeTest::SetUp();
    if (HasFatalFailure()) return;
    buildScene();
  }
  void TearDown() override {
    if (device) {
      vkDeviceWaitIdle(device);
      destroyAccel(tlas);
      destroyAccel(blas);
    }
    RuntimeTest::TearDown();
  }

  // One triangle BLAS, a TLAS of three instances (custom index 100 + i); the instance buffer is freed.
  void buildScene() {
    blas = buildTriangleBlas();
    const VkAccelerationStructureInstanceKHR instances[3] = {identityInstance(blas.address, 100), identityInstance(blas.address, 101),
                                                             identityInstance(blas.address, 102)};
    tlas = buildTlas(instances);
  }

  Accel blas, tlas;
};

TEST_F(RuntimeDispatch, DispatchInfoSideBufferAndSelector) {
  auto markLowered = hook<MarkLowered>("vkSerEmulationTestMarkLowered");
  auto getSelector = hook<GetSelector>("vkSerEmulationTestGetSelector");
  ASSERT_TRUE(markLowered && getSelector) << "VK_SER_EMULATION_TEST_HOOKS=1 exposes the test hooks";

  VkDescriptorSetLayout dsl;
  ASSERT_EQ(createOutSetLayout(true, &dsl), VK_SUCCESS);
  // The application's layout (set 0); the pipeline is made with one that also has a set like the layer's at 1 (a
  // uniform buffer for every ray tracing stage), as the layer's twin of the application's layout has.
  VkPipelineLayout layout;
  ASSERT_EQ(createPipelineLayout(dsl, {}, &layout), VK_SUCCESS);
  const VkDescriptorSetLayoutBinding ub{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1,
                                        VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_ANY_HIT_BIT_KHR |
                                            VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR | VK_SHADER_STAGE_MISS_BIT_KHR |
                                            VK_SHADER_STAGE_INTERSECTION_BIT_KHR | VK_SHADER_STAGE_CALLABLE_BIT_KHR};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  dslci.bindingCount = 1;
  dslci.pBindings = &ub;
  VkDescriptorSetLayout layerLike;
  ASSERT_EQ(vkCreateDescriptorSetLayout(device, &dslci, nullptr, &layerLike), VK_SUCCESS);
  const VkDescriptorSetLayout both[2] = {dsl, layerLike};
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  plci.setLayoutCount = 2;
  plci.pSetLayouts = both;
  VkPipelineLayout twinLike;
  ASSERT_EQ(vkCreatePipelineLayout(device, &plci, nullptr, &twinLike), VK_SUCCESS);
  VkPipeline pipeline = createRaygenPipeline(twinLike, compile(kReadDispatchInfo, VK_SHADER_STAGE_RAYGEN_BIT_KHR));
  ASSERT_NE(pipeline, VK_NULL_HANDLE);
  // Entry 0 = set 0 binding 1; the TLAS list follows.
  const uint32_t asBinding[4] = {0, 1, 1, 0};
  ASSERT_EQ(markLowered(device, pipeline, layout, 1, asBinding, 1, VK_TRUE), VK_SUCCESS);

  HostBuffer out = createBuffer(4096, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  VkDescriptorPool dpool;
  VkDescriptorSet set;
  ASSERT_EQ(allocateOutSet(dsl, out, &tlas.as, &dpool, &set), VK_SUCCESS);

  // SBT: raygen record, then 2 miss records and 100 hit records (never reached: nothing is traced).
  const uint32_t hs = rtProps.shaderGroupHandleSize, base = rtProps.shaderGroupBaseAlignment;
  const uint32_t stride = (hs + rtProps.shaderGroupHandleAlignment - 1) / rtProps.shaderGroupHandleAlignment *
                          rtProps.shaderGroupHandleAlignment;
  Sbt sbt;
  ASSERT_EQ(createSbt(pipeline, 1, 4 * base + 102 * stride, sbt), VK_SUCCESS);
  const VkDeviceAddress start = sbt.start;
  const VkStridedDeviceAddressRegionKHR rgen{start, stride, stride}, miss{start + base, stride, 2 * stride},
      hit{start + 2 * base, stride, 100 * stride}, none{};

  VkCommandBuffer cb;
  ASSERT_EQ(allocateCommandBuffer(&cb), VK_SUCCESS);
  // Twice through one command buffer: both submits get the queue's side buffer (DESIGN.md "Side buffer"), so the
  // second trace reads what the first one wrote there (nothing clears it; a lowered ray generation sets its own
  // mode). Between the second recording and its submit, 40 more TLASes are created: more than the entry table had
  // room for, so the submit must move the table to list them all.
  constexpr uint32_t kLate = 40;
  HostBuffer lateStorage = createBuffer(kLate * 4096, VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR);
  std::vector<VkAccelerationStructureKHR> late(kLate);
  std::set<VkDeviceAddress> lateAddresses;
  VkDeviceAddress firstSide = 0;
  for (int round = 0; round < 2; ++round) {
    SCOPED_TRACE(round);
    std::memset(out.mapped, 0xFF, 4096);
    ASSERT_EQ(vkResetCommandBuffer(cb, 0), VK_SUCCESS);
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    vkBeginCommandBuffer(cb, &bi);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, layout, 0, 1, &set, 0, nullptr);
    vkCmdTraceRaysKHR(cb, &rgen, &miss, &hit, &none, kRays, 1, 1);
    hostReadBarrier(cb);
    ASSERT_EQ(vkEndCommandBuffer(cb), VK_SUCCESS);
    if (round == 1)
      for (uint32_t i = 0; i < kLate; ++i) {
        ASSERT_EQ(createUnbuiltTlas(lateStorage, i, &late[i]), VK_SUCCESS);
        VkAccelerationStructureDeviceAddressInfoKHR ai{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR};
        ai.accelerationStructure = late[i];
        lateAddresses.insert(vkGetAccelerationStructureDeviceAddressKHR(device, &ai));
      }
    ASSERT_EQ(submitRecorded(cb), VK_SUCCESS);

    const auto* o = static_cast<const uint32_t*>(out.mapped);
    auto addr = [&](uint32_t word) { return VkDeviceAddress(o[word]) | VkDeviceAddress(o[word + 1]) << 32; };
    VkAccelerationStructureKHR selector;
    uint32_t selectorRecords;
    getSelector(device, &selector, &selectorRecords);
    ASSERT_NE(selector, VK_NULL_HANDLE) << "the submit builds the selector";
    VkAccelerationStructureDeviceAddressInfoKHR sai{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR};
    sai.accelerationStructure = selector;
    EXPECT_NE(addr(0), 0u) << "side buffer address";
    if (round == 0) firstSide = addr(0);
    EXPECT_EQ(addr(0), firstSide) << "the queue's side buffer, the same for both submits";
    EXPECT_EQ(o[2], kRays) << "capacity: the largest trace submitted to the queue";
    EXPECT_EQ(o[3], 78u) << "slot words (kSlotWords: the test hook's pipeline declares none of its own)";
    EXPECT_EQ(addr(4), vkGetAccelerationStructureDeviceAddressKHR(device, &sai)) << "selector address";
    EXPECT_EQ(o[6], 128u) << "selector records: the power of two >= 100 hit records";
    EXPECT_EQ(selectorRecords, 128u);
    EXPECT_EQ(o[7], hs);
    // Words 8-19: the miss and hit regions as VkTraceRaysIndirectCommand2KHR holds them (address, size, stride).
    EXPECT_EQ(addr(8), miss.deviceAddress);
    EXPECT_EQ(addr(10), miss.size);
    EXPECT_EQ(addr(12), miss.stride);
    EXPECT_EQ(addr(14), hit.deviceAddress);
    EXPECT_EQ(addr(16), hit.size);
    EXPECT_EQ(addr(18), hit.stride);
    EXPECT_NE(addr(21), 0u) << "AS entry table address";
    EXPECT_EQ(o[23], 0u) << "no execute beyond the selector";
    const uint32_t listed = round == 0 ? 1 : 1 + kLate;
    ASSERT_EQ(o[20], listed) << "TLAS list: every live TLAS";
    bool tlasListed = false;
    std::set<VkDeviceAddress> lateListed;
    for (uint32_t e = 0; e < 1 + listed; ++e) {
      SCOPED_TRACE(e == 0 ? "descriptor entry" : "TLAS list entry " + std::to_string(e - 1));
      const uint32_t at = 24 + 8 * e;
      if (e > 0 && addr(at) != tlas.address) {
        lateListed.insert(addr(at));
        EXPECT_EQ(o[at + 4], 0u) << "an unbuilt TLAS has no instances";
        continue;
      }
      EXPECT_EQ(addr(at), tlas.address);
      EXPECT_NE(addr(at + 2), 0u) << "instance copy address";
      EXPECT_EQ(o[at + 4], 3u) << "instance count";
      tlasListed |= e > 0;
    }
    EXPECT_TRUE(tlasListed) << "the scene's TLAS is in the list";
    EXPECT_EQ(lateListed, round == 0 ? std::set<VkDeviceAddress>{} : lateAddresses) << "the TLASes created after the recording";
    EXPECT_EQ(o[600], 101u) << "instance 1's custom index, read through the copy";
    if (round == 1) {
      for (uint32_t i = 0; i < kRays; ++i) EXPECT_EQ(o[640 + i], 0xDEADu) << "mode word of ray " << i << " as round 0 left it";
    }
  }
  for (VkAccelerationStructureKHR a : late) vkDestroyAccelerationStructureKHR(device, a, nullptr);
  destroy(lateStorage);
  vkFreeCommandBuffers(device, pool, 1, &cb);
  vkDestroyPipelineLayout(device, twinLike, nullptr);
  vkDestroyDescriptorSetLayout(device, layerLike, nullptr);
  destroyRaygen(sbt, out, dpool, pipeline, layout, dsl);
}

}  // namespace
}  // namespace serlayer::test
