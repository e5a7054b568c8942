// Test vkCmdTraceRaysIndirect2KHR of an SER pipeline (issue 25 item 3): the lowered execute reaches the hit and
// miss records of the regions in the command (device memory, written here by vkCmdUpdateBuffer), as
// vkCmdTraceRaysKHR with the same regions does; the regions are read at each execution; an execute beyond the
// selector the layer sizes for such traces (setting indirect_hit_records) is reported once the command buffer is
// reset; a pipeline that is not lowered gets no command of the layer's.
#include <cstdlib>
#include <cstring>

#include "runtime_fixture.h"

namespace serlayer::test {
namespace {

using LayerCommands = VkResult(VKAPI_PTR*)(VkDevice, VkCommandBuffer, uint32_t*);

// Ray i: even rays hit the instance at x = 0 and execute hit record `record[i]` (set on the object), odd rays
// start at x = 5, miss with miss index (i / 2) % 2 and execute that miss record. Each leaves what the executed
// shader wrote and the word of the record its shader-record handle names.
const char* kRaygen = R"(#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_shader_invocation_reorder : require
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require
layout(set = 0, binding = 0) buffer Out { uint o[]; };
layout(set = 0, binding = 1) uniform accelerationStructureEXT tlas;
layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer Record { uint value; };
layout(location = 0) rayPayloadEXT uint payload;
hitObjectEXT h;
void main() {
  uint id = gl_LaunchIDEXT.x;
  uint record = o[3u * id + 2u];
  hitObjectTraceRayEXT(h, tlas, gl_RayFlagsOpaqueEXT, 0xFFu, 0u, 0u, (id / 2u) % 2u,
                       vec3(id % 2u == 0u ? 0.0 : 5.0, 0.0, -1.0), 0.0, vec3(0.0, 0.0, 1.0), 10.0, 0);
  if (hitObjectIsHitEXT(h)) hitObjectSetShaderBindingTableRecordIndexEXT(h, record);
  payload = 0u;
  hitObjectExecuteShaderEXT(h, 0);
  o[3u * id] = payload;
  o[3u * id + 1u] = Record(hitObjectGetShaderRecordBufferHandleEXT(h)).value;
})";

const char* kClosestHit = R"(#version 460
#extension GL_EXT_ray_tracing : require
layout(location = 0) rayPayloadInEXT uint payload;
layout(shaderRecordEXT, std430) buffer R { uint value; };
void main() { payload = 100000u + value; })";

const char* kMiss = R"(#version 460
#extension GL_EXT_ray_tracing : require
layout(location = 0) rayPayloadInEXT uint payload;
layout(shaderRecordEXT, std430) buffer R { uint value; };
void main() { payload = 200000u + value; })";

class Indirect2 : public RuntimeTest {
 protected:
  void SetUp() override {
    RuntimeTest::SetUp();
    if (!HasFatalFailure() && !rtMaintenance1) GTEST_SKIP() << "the device has no rayTracingPipelineTraceRaysIndirect2";
  }

  // The pipeline, a TLAS of one instance at x = 0, and an SBT: raygen | 2 miss records (word 1000 + m) | two hit
  // regions of hitRecords records each (record r of region k holds 10000 k + r), each region base-aligned.
  void build(uint32_t hitRecords);
  void teardown();
  VkStridedDeviceAddressRegionKHR raygen() const { return {start, hs, hs}; }
  VkStridedDeviceAddressRegionKHR miss() const { return {start + base, stride, 2 * VkDeviceSize(stride)}; }
  VkStridedDeviceAddressRegionKHR hit(uint32_t k) const { return {hitStart + k * hitBytes, stride, hitBytes}; }
  VkTraceRaysIndirectCommand2KHR command(uint32_t k, uint32_t rays) const;
  // Ray i's record index in, nothing out.
  void resetOut(const std::vector<uint32_t>& records);
  void bindAll(VkCommandBuffer cb) const;
  // A new command buffer, ended: bindAll, the Indirect2 trace of `indirect`, the host-read barrier.
  void recordIndirect2(VkCommandBuffer* cb);
  // vkCmdUpdateBuffer of the command into `indirect`, then the barrier an application gives the indirect read.
  void writeCommand(VkCommandBuffer cb, const VkTraceRaysIndirectCommand2KHR& c) const;

  uint32_t hs = 0, base = 0, stride = 0;
  VkDeviceSize hitBytes = 0;
  VkDeviceAddress start = 0, hitStart = 0;
  Accel blas, tlas;
  VkDescriptorSetLayout dsl = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
  Sbt table;
  HostBuffer out, indirect;
  VkDescriptorPool dpool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
  static constexpr uint32_t kRays = 8;
};

void Indirect2::build(uint32_t hitRecords) {
  blas = buildTriangleBlas();
  const VkAccelerationStructureInstanceKHR inst[1] = {identityInstance(blas.address, 0)};
  tlas = buildTlas(inst);
  ASSERT_EQ(createOutSetLayout(true, &dsl), VK_SUCCESS);
  ASSERT_EQ(createPipelineLayout(dsl, {}, &layout), VK_SUCCESS);
  const auto G = VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR;
  pipeline = createPipeline(layout,
                            {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, compile(kRaygen, VK_SHADER_STAGE_RAYGEN_BIT_KHR)},
                             {VK_SHADER_STAGE_MISS_BIT_KHR, compile(kMiss, VK_SHADER_STAGE_MISS_BIT_KHR)},
                             {VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, compile(kClosestHit, VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR)}},
                            {group(G, 0), group(G, 1),
                             group(VK_RAY_TRACING_SHADER_GROUP_TYPE_TRIANGLES_HIT_GROUP_KHR, VK_SHADER_UNUSED_KHR, 2)});
  ASSERT_NE(pipeline, VK_NULL_HANDLE) << "see stderr for the lowering's message";
  hs = rtProps.shaderGroupHandleSize;
  base = rtProps.shaderGroupBaseAlignment;
  const uint32_t ha = rtProps.shaderGroupHandleAlignment;
  stride = (hs + 4 + ha - 1) / ha * ha;
  hitBytes = (VkDeviceSize(hitRecords) * stride + base - 1) / base * base;
  const VkDeviceSize missBytes = (2 * VkDeviceSize(stride) + base - 1) / base * base;
  std::vector<uint8_t> handles(3 * hs);
  ASSERT_EQ(vkGetRayTracingShaderGroupHandlesKHR(device, pipeline, 0, 3, handles.size(), handles.data()), VK_SUCCESS);
  table.buffer = createBuffer(2 * base + missBytes + 2 * hitBytes, VK_BUFFER_USAGE_SHADER_BINDING_TABLE_BIT_KHR);
  start = table.start = (table.buffer.address + base - 1) / base * base;
  hitStart = start + base + missBytes;
  auto* bytes = static_cast<uint8_t*>(table.buffer.mapped) + (start - table.buffer.address);
  std::memcpy(bytes, &handles[0], hs);
  for (uint32_t m = 0; m < 2; ++m) {
    const uint32_t value = 1000 + m;
    std::memcpy(bytes + base + m * stride, &handles[hs], hs);
    std::memcpy(bytes + base + m * stride + hs, &value, 4);
  }
  for (uint32_t k = 0; k < 2; ++k)
    for (uint32_t r = 0; r < hitRecords; ++r) {
      uint8_t* rec = bytes + (hitStart - start) + k * hitBytes + r * stride;
      const uint32_t value = 10000 * k + r;
      std::memcpy(rec, &handles[2 * hs], hs);
      std::memcpy(rec + hs, &value, 4);
    }
  out = createBuffer(kRays * 12, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  indirect = createBuffer(sizeof(VkTraceRaysIndirectCommand2KHR),
                          VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  ASSERT_EQ(allocateOutSet(dsl, out, &tlas.as, &dpool, &set), VK_SUCCESS);
}

void Indirect2::teardown() {
  destroy(indirect);
  destroyRaygen(table, out, dpool, pipeline, layout, dsl);
  destroyAccel(tlas);
  destroyAccel(blas);
}

VkTraceRaysIndirectCommand2KHR Indirect2::command(uint32_t k, uint32_t rays) const {
  VkTraceRaysIndirectCommand2KHR c{};
  const VkStridedDeviceAddressRegionKHR r = raygen(), m = miss(), h = hit(k);
  c.raygenShaderRecordAddress = r.deviceAddress;
  c.raygenShaderRecordSize = r.size;
  c.missShaderBindingTableAddress = m.deviceAddress;
  c.missShaderBindingTableSize = m.size;
  c.missShaderBindingTableStride = m.stride;
  c.hitShaderBindingTableAddress = h.deviceAddress;
  c.hitShaderBindingTableSize = h.size;
  c.hitShaderBindingTableStride = h.stride;
  c.width = rays;
  c.height = c.depth = 1;
  return c;
}

void Indirect2::resetOut(const std::vector<uint32_t>& records) {
  auto* o = static_cast<uint32_t*>(out.mapped);
  for (uint32_t i = 0; i < kRays; ++i) {
    o[3 * i] = o[3 * i + 1] = 0xFFFFFFFFu;
    o[3 * i + 2] = records[i];
  }
}

void Indirect2::recordIndirect2(VkCommandBuffer* cb) {
  ASSERT_EQ(allocateCommandBuffer(cb), VK_SUCCESS);
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  ASSERT_EQ(vkBeginCommandBuffer(*cb, &bi), VK_SUCCESS);
  bindAll(*cb);
  vkCmdTraceRaysIndirect2KHR(*cb, indirect.address);
  hostReadBarrier(*cb);
  ASSERT_EQ(vkEndCommandBuffer(*cb), VK_SUCCESS);
}

void Indirect2::bindAll(VkCommandBuffer cb) const {
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, layout, 0, 1, &set, 0, nullptr);
}

void Indirect2::writeCommand(VkCommandBuffer cb, const VkTraceRaysIndirectCommand2KHR& c) const {
  vkCmdUpdateBuffer(cb, indirect.buffer, 0, sizeof c, &c);
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_TRANSFER_WRITE_BIT,
                     VK_ACCESS_INDIRECT_COMMAND_READ_BIT};
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, 0, 1, &mb, 0, nullptr, 0,
                       nullptr);
}

std::vector<uint32_t> words(const HostBuffer& b, size_t n) {
  const auto* p = static_cast<const uint32_t*>(b.mapped);
  return std::vector<uint32_t>(p, p + n);
}

TEST_F(Indirect2, ExecutesTheCommandsRecordsAsTraceRaysDoes) {
  constexpr uint32_t kHitRecords = 16;
  build(kHitRecords);
  ASSERT_FALSE(HasFatalFailure());
  const std::vector<uint32_t> records = {3, 0, 15, 0, 0, 0, 7, 0};  // even rays' hit records

  // vkCmdTraceRaysKHR with region 1, the reference.
  resetOut(records);
  submitAndWait([&](VkCommandBuffer cb) {
    bindAll(cb);
    const VkStridedDeviceAddressRegionKHR r = raygen(), m = miss(), h = hit(1), none{};
    vkCmdTraceRaysKHR(cb, &r, &m, &h, &none, kRays, 1, 1);
    hostReadBarrier(cb);
  });
  const std::vector<uint32_t> direct = words(out, 3 * kRays);
  for (uint32_t i = 0; i < kRays; ++i) {
    SCOPED_TRACE(i);
    // Hit: record records[i] of region 1 (10000 + r); miss: record (i / 2) % 2 (1000 + m).
    const uint32_t rec = i % 2 == 0 ? 10000 + records[i] : 1000 + (i / 2) % 2;
    EXPECT_EQ(direct[3 * i], (i % 2 == 0 ? 100000 : 200000) + rec) << "the executed shader's record";
    EXPECT_EQ(direct[3 * i + 1], rec) << "the object's shader-record handle";
  }

  // The same regions in an Indirect2 command the device writes; one recording submitted twice, the command
  // pointing at region 0 the second time (vkCmdUpdateBuffer of a new command before the trace).
  VkCommandBuffer cb;
  ASSERT_EQ(allocateCommandBuffer(&cb), VK_SUCCESS);
  for (uint32_t k : {1u, 0u}) {
    SCOPED_TRACE("region " + std::to_string(k));
    resetOut(records);
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    ASSERT_EQ(vkBeginCommandBuffer(cb, &bi), VK_SUCCESS);
    writeCommand(cb, command(k, kRays));
    bindAll(cb);
    vkCmdTraceRaysIndirect2KHR(cb, indirect.address);
    hostReadBarrier(cb);
    ASSERT_EQ(vkEndCommandBuffer(cb), VK_SUCCESS) << "the layer refused the Indirect2 trace";
    ASSERT_EQ(submitRecorded(cb), VK_SUCCESS);
    const std::vector<uint32_t> o = words(out, 3 * kRays);
    for (uint32_t i = 0; i < kRays; ++i) {
      SCOPED_TRACE(i);
      const uint32_t shift = i % 2 == 0 && k == 0 ? 10000 : 0;  // region 0's records hold 10000 less
      EXPECT_EQ(o[3 * i], direct[3 * i] - shift);
      EXPECT_EQ(o[3 * i + 1], direct[3 * i + 1] - shift);
    }
  }
  vkFreeCommandBuffers(device, pool, 1, &cb);
  std::lock_guard lock(messagesMutex);
  EXPECT_TRUE(layerMessages.empty()) << layerMessages.front();
  teardown();
}

TEST_F(Indirect2, RecordedOnceTheCommandIsReadAtEachExecution) {
  constexpr uint32_t kHitRecords = 16;
  build(kHitRecords);
  ASSERT_FALSE(HasFatalFailure());
  const std::vector<uint32_t> records = {5, 0, 9, 0, 1, 0, 2, 0};
  VkCommandBuffer cb = VK_NULL_HANDLE;
  recordIndirect2(&cb);
  ASSERT_FALSE(HasFatalFailure());
  for (uint32_t k : {0u, 1u}) {
    SCOPED_TRACE("region " + std::to_string(k));
    // Host writes before the submit: visible to every device access of it.
    const VkTraceRaysIndirectCommand2KHR c = command(k, kRays);
    std::memcpy(indirect.mapped, &c, sizeof c);
    resetOut(records);
    ASSERT_EQ(submitRecorded(cb), VK_SUCCESS);
    const std::vector<uint32_t> o = words(out, 3 * kRays);
    for (uint32_t i = 0; i < kRays; i += 2) {
      SCOPED_TRACE(i);
      EXPECT_EQ(o[3 * i], 100000 + 10000 * k + records[i]);
      EXPECT_EQ(o[3 * i + 1], 10000 * k + records[i]);
    }
  }
  vkFreeCommandBuffers(device, pool, 1, &cb);
  teardown();
}

TEST_F(Indirect2, OnlyALoweredPipelineGetsTheLayersCommands) {
  build(4);
  ASSERT_FALSE(HasFatalFailure());
  auto layerCommands = hook<LayerCommands>("vkSerEmulationTestLayerCommands");
  ASSERT_NE(layerCommands, nullptr) << "VK_SER_EMULATION_TEST_HOOKS=1 exposes the test hooks";
  // A pipeline without SER on the same device.
  VkPipelineLayoutCreateInfo empty{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  VkPipelineLayout plain;
  ASSERT_EQ(vkCreatePipelineLayout(device, &empty, nullptr, &plain), VK_SUCCESS);
  VkPipeline nonSer = createRaygenPipeline(plain, compile(R"(#version 460
#extension GL_EXT_ray_tracing : require
void main() {})", VK_SHADER_STAGE_RAYGEN_BIT_KHR));
  ASSERT_NE(nonSer, VK_NULL_HANDLE);
  Sbt nonSerSbt;
  ASSERT_EQ(createSbt(nonSer, 1, base + hs, nonSerSbt), VK_SUCCESS);
  HostBuffer nonSerCommand = createBuffer(sizeof(VkTraceRaysIndirectCommand2KHR), VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
  VkTraceRaysIndirectCommand2KHR c{};
  c.raygenShaderRecordAddress = nonSerSbt.start;
  c.raygenShaderRecordSize = hs;
  c.width = c.height = c.depth = 1;
  std::memcpy(nonSerCommand.mapped, &c, sizeof c);
  const VkTraceRaysIndirectCommand2KHR lowered = command(0, kRays);
  std::memcpy(indirect.mapped, &lowered, sizeof lowered);
  resetOut(std::vector<uint32_t>(kRays, 0));

  uint32_t afterPlain = 0, afterLowered = 0;
  submitAndWait([&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, nonSer);
    vkCmdTraceRaysIndirect2KHR(cb, nonSerCommand.address);
    layerCommands(device, cb, &afterPlain);
    bindAll(cb);
    vkCmdTraceRaysIndirect2KHR(cb, indirect.address);
    layerCommands(device, cb, &afterLowered);
    hostReadBarrier(cb);
  });
  EXPECT_EQ(afterPlain, 0u) << "the layer recorded commands around a trace it does not lower";
  // Before the lowered trace: the barrier before the copy, the copy, the barrier after it (with the side buffer's)
  // and the set bind; after it: the barrier making the beyond-selector word visible to the host.
  EXPECT_EQ(afterLowered, 5u);
  EXPECT_EQ(static_cast<const uint32_t*>(out.mapped)[0], 100000u) << "the lowered trace ran";

  destroy(nonSerCommand);
  destroy(nonSerSbt.buffer);
  vkDestroyPipeline(device, nonSer, nullptr);
  vkDestroyPipelineLayout(device, plain, nullptr);
  teardown();
}

// The selector covers 64 records (its minimum) for Indirect2 traces on this instance.
class Indirect2SmallSelector : public Indirect2 {
 protected:
  void SetUp() override {
    setenv("VK_SER_EMULATION_INDIRECT_HIT_RECORDS", "1", 1);
    Indirect2::SetUp();
    unsetenv("VK_SER_EMULATION_INDIRECT_HIT_RECORDS");
  }
};

TEST_F(Indirect2SmallSelector, AnExecuteBeyondTheSelectorIsReportedAtTheReset) {
  constexpr uint32_t kHitRecords = 80;
  build(kHitRecords);
  ASSERT_FALSE(HasFatalFailure());
  // Rays 0 and 2 execute records 70 and 66, beyond the 64 the selector reaches but inside the 80 of the region;
  // ray 4 executes record 5.
  const std::vector<uint32_t> records = {70, 0, 66, 0, 5, 0, 1, 0};
  const VkTraceRaysIndirectCommand2KHR c = command(1, kRays);
  std::memcpy(indirect.mapped, &c, sizeof c);
  resetOut(records);
  VkCommandBuffer cb = VK_NULL_HANDLE;
  recordIndirect2(&cb);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_EQ(submitRecorded(cb), VK_SUCCESS);
  const std::vector<uint32_t> o = words(out, 3 * kRays);
  EXPECT_EQ(o[0], 0u) << "record 70 is beyond the selector: nothing ran";
  EXPECT_EQ(o[6], 0u) << "record 66 likewise";
  EXPECT_EQ(o[12], 100000u + 10005u) << "record 5 ran";
  {
    std::lock_guard lock(messagesMutex);
    EXPECT_TRUE(layerMessages.empty()) << "reported before the host may read the command buffer's memory";
  }
  ASSERT_EQ(vkResetCommandBuffer(cb, 0), VK_SUCCESS);
  {
    std::lock_guard lock(messagesMutex);
    ASSERT_EQ(layerMessages.size(), 1u);
    const std::string& m = layerMessages[0];
    EXPECT_NE(m.find("hit record 70,"), std::string::npos) << m << " (the largest index)";
    EXPECT_NE(m.find("beyond the 64 records"), std::string::npos) << m;
    EXPECT_NE(m.find("indirect_hit_records (now 1)"), std::string::npos) << m;
    EXPECT_NE(m.find("VK_SER_EMULATION_INDIRECT_HIT_RECORDS"), std::string::npos) << m;
    layerMessages.clear();
  }
  // Reset again (and freed): reported once.
  ASSERT_EQ(vkResetCommandBuffer(cb, 0), VK_SUCCESS);
  vkFreeCommandBuffers(device, pool, 1, &cb);
  {
    std::lock_guard lock(messagesMutex);
    EXPECT_TRUE(layerMessages.empty());
  }
  teardown();
}

TEST_F(Indirect2SmallSelector, ExecutesWithinTheSelectorAreNotReported) {
  build(80);
  ASSERT_FALSE(HasFatalFailure());
  const VkTraceRaysIndirectCommand2KHR c = command(0, kRays);
  std::memcpy(indirect.mapped, &c, sizeof c);
  resetOut({63, 0, 0, 0, 1, 0, 2, 0});
  VkCommandBuffer cb = VK_NULL_HANDLE;
  recordIndirect2(&cb);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_EQ(submitRecorded(cb), VK_SUCCESS);
  EXPECT_EQ(static_cast<const uint32_t*>(out.mapped)[0], 100063u) << "record 63, the selector's last, ran";
  vkFreeCommandBuffers(device, pool, 1, &cb);
  {
    std::lock_guard lock(messagesMutex);
    EXPECT_TRUE(layerMessages.empty()) << layerMessages.front();
  }
  teardown();
}

}  // namespace
}  // namespace serlayer::test
