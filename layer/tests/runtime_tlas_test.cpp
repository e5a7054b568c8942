// Test that a top-level build through the layer leaves the layer a copy of the instances that outlives
// the application's instance buffer (which the application frees right after the build).
#include <cstring>

#include "runtime_fixture.h"

namespace serlayer::test {
namespace {

using GetInstanceCopy = VkResult(VKAPI_PTR*)(VkDevice, VkAccelerationStructureKHR, uint32_t*,
                                             VkAccelerationStructureInstanceKHR*);

using RuntimeTlas = RuntimeTest;

VkAccelerationStructureInstanceKHR makeInstance(uint32_t i, VkDeviceAddress blas) {
  VkAccelerationStructureInstanceKHR v{};
  v.transform.matrix[0][0] = v.transform.matrix[1][1] = v.transform.matrix[2][2] = 1.0f + float(i);
  v.transform.matrix[0][3] = float(i) * 10.0f;
  v.instanceCustomIndex = 100 + i;
  v.mask = 0xF0 | (i & 0xF);
  v.instanceShaderBindingTableRecordOffset = 3 * i;
  v.flags = i % 2 ? VK_GEOMETRY_INSTANCE_FORCE_OPAQUE_BIT_KHR : 0;
  v.accelerationStructureReference = blas;
  return v;
}

TEST_F(RuntimeTlas, BuildLeavesInstanceCopyAfterTheInstanceBufferIsFreed) {
  auto getCopy = hook<GetInstanceCopy>("vkSerEmulationTestGetInstanceCopy");
  ASSERT_NE(getCopy, nullptr) << "VK_SER_EMULATION_TEST_HOOKS=1 exposes the test hooks";

  // Two builds: a small one from an offset into the buffer, then one larger than the layer's first copy
  // (64 instances), which must grow it.
  for (const uint32_t count : {3u, 100u}) {
    SCOPED_TRACE(count);
    Accel blas = buildTriangleBlas();
    // One instance before the range: primitiveOffset skips it (it must be a multiple of 16 bytes).
    std::vector<VkAccelerationStructureInstanceKHR> inst(count + 1);
    for (uint32_t i = 0; i <= count; ++i) inst[i] = makeInstance(i, blas.address);
    const std::vector<VkAccelerationStructureInstanceKHR> expected(inst.begin() + 1, inst.end());
    Accel tlas = buildTlas(inst, 1);  // frees the instance buffer right after the build, as the suite does

    uint32_t n = 0;
    ASSERT_EQ(getCopy(device, tlas.as, &n, nullptr), VK_SUCCESS);
    ASSERT_EQ(n, count);
    std::vector<VkAccelerationStructureInstanceKHR> copy(n);
    ASSERT_EQ(getCopy(device, tlas.as, &n, copy.data()), VK_SUCCESS);
    for (uint32_t i = 0; i < count; ++i)
      EXPECT_EQ(std::memcmp(&copy[i], &expected[i], sizeof copy[i]), 0) << "instance " << i;

    destroyAccel(tlas);
    destroyAccel(blas);
  }
}

TEST_F(RuntimeTlas, ArrayOfPointersInstancesFailTheCommandBuffer) {
  // Test that instance data the layer cannot copy on the device makes vkEndCommandBuffer fail rather
  // than leave a silently wrong copy (DESIGN.md).
  HostBuffer pointers = createBuffer(64, VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR);
  std::memset(pointers.mapped, 0, 64);
  VkAccelerationStructureGeometryKHR top{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
  top.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
  top.geometry.instances = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR};
  top.geometry.instances.arrayOfPointers = VK_TRUE;
  top.geometry.instances.data.deviceAddress = pointers.address;
  VkCommandBuffer cb;
  ASSERT_EQ(allocateCommandBuffer(&cb), VK_SUCCESS);
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  vkBeginCommandBuffer(cb, &bi);
  HostBuffer scratch;
  Accel tlas = buildAccel(cb, top, VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, 1, 0, scratch);
  EXPECT_EQ(vkEndCommandBuffer(cb), VK_ERROR_UNKNOWN);
  // The failed build claims no instance: a later dispatch must not bound its reads by a count the copy lacks.
  auto getCopy = hook<GetInstanceCopy>("vkSerEmulationTestGetInstanceCopy");
  ASSERT_NE(getCopy, nullptr);
  uint32_t count = 99;
  EXPECT_EQ(getCopy(device, tlas.as, &count, nullptr), VK_SUCCESS);
  EXPECT_EQ(count, 0u);
  // The next recording starts clean.
  vkBeginCommandBuffer(cb, &bi);
  EXPECT_EQ(vkEndCommandBuffer(cb), VK_SUCCESS);
  vkFreeCommandBuffers(device, pool, 1, &cb);
  destroyAccel(tlas);
  destroy(scratch);
  destroy(pointers);
}

}  // namespace
}  // namespace serlayer::test
