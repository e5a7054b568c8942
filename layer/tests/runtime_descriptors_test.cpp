// Test that the layer's record of acceleration-structure descriptors follows writes (rolling over to the
// next binding), copies and update templates, as the spec's "Descriptor Set Updates" defines them.
#include <cstddef>

#include "runtime_fixture.h"

namespace serlayer::test {
namespace {

using GetDescriptorAs = VkResult(VKAPI_PTR*)(VkDevice, VkDescriptorSet, uint32_t, uint32_t, VkAccelerationStructureKHR*);

using RuntimeDescriptors = RuntimeTest;

TEST_F(RuntimeDescriptors, WritesCopiesAndTemplatesAreTracked) {
  auto get = hook<GetDescriptorAs>("vkSerEmulationTestGetDescriptorAs");
  ASSERT_NE(get, nullptr) << "VK_SER_EMULATION_TEST_HOOKS=1 exposes the test hooks";
  // Four TLAS objects (never built: a descriptor only needs the handle).
  HostBuffer storage = createBuffer(4 * 4096, VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR);
  VkAccelerationStructureKHR t[4];
  for (uint32_t i = 0; i < 4; ++i) ASSERT_EQ(createUnbuiltTlas(storage, i, &t[i]), VK_SUCCESS);
  const auto AS = VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
  const VkShaderStageFlags rg = VK_SHADER_STAGE_RAYGEN_BIT_KHR;
  VkDescriptorSetLayoutBinding bindings[3] = {{0, AS, 3, rg}, {1, AS, 1, rg}, {3, AS, 2, rg}};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  dslci.bindingCount = 3;
  dslci.pBindings = bindings;
  VkDescriptorSetLayout dsl;
  ASSERT_EQ(vkCreateDescriptorSetLayout(device, &dslci, nullptr, &dsl), VK_SUCCESS);
  VkDescriptorPoolSize ps{AS, 12};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dpci.maxSets = 2;
  dpci.poolSizeCount = 1;
  dpci.pPoolSizes = &ps;
  VkDescriptorPool dpool;
  ASSERT_EQ(vkCreateDescriptorPool(device, &dpci, nullptr, &dpool), VK_SUCCESS);
  VkDescriptorSetLayout layouts[2] = {dsl, dsl};
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  dsai.descriptorPool = dpool;
  dsai.descriptorSetCount = 2;
  dsai.pSetLayouts = layouts;
  VkDescriptorSet a, b, sets[2];
  ASSERT_EQ(vkAllocateDescriptorSets(device, &dsai, sets), VK_SUCCESS);
  a = sets[0];
  b = sets[1];
  auto at = [&](VkDescriptorSet s, uint32_t binding, uint32_t element) {
    VkAccelerationStructureKHR h = VK_NULL_HANDLE;
    EXPECT_EQ(get(device, s, binding, element, &h), VK_SUCCESS);
    return h;
  };

  // Three descriptors from (0, 1): elements 1 and 2 of binding 0, then element 0 of binding 1.
  VkWriteDescriptorSetAccelerationStructureKHR was{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_ACCELERATION_STRUCTURE_KHR};
  was.accelerationStructureCount = 3;
  was.pAccelerationStructures = t;
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, &was};
  w.dstSet = a;
  w.dstBinding = 0;
  w.dstArrayElement = 1;
  w.descriptorCount = 3;
  w.descriptorType = AS;
  // Copy two descriptors from a's (0, 1) into b's binding 3 (applied after the writes of the same call).
  VkCopyDescriptorSet c{VK_STRUCTURE_TYPE_COPY_DESCRIPTOR_SET};
  c.srcSet = a;
  c.srcBinding = 0;
  c.srcArrayElement = 1;
  c.dstSet = b;
  c.dstBinding = 3;
  c.descriptorCount = 2;
  vkUpdateDescriptorSets(device, 1, &w, 1, &c);
  EXPECT_EQ(at(a, 0, 0), VK_NULL_HANDLE);
  EXPECT_EQ(at(a, 0, 1), t[0]);
  EXPECT_EQ(at(a, 0, 2), t[1]);
  EXPECT_EQ(at(a, 1, 0), t[2]);
  EXPECT_EQ(at(b, 3, 0), t[0]);
  EXPECT_EQ(at(b, 3, 1), t[1]);

  // A template: (0, 0) and (3, 1) from a packed struct.
  struct Data { VkAccelerationStructureKHR first, second; } data{t[3], t[2]};
  VkDescriptorUpdateTemplateEntry entries[2] = {{0, 0, 1, AS, offsetof(Data, first), 0},
                                                {3, 1, 1, AS, offsetof(Data, second), 0}};
  VkDescriptorUpdateTemplateCreateInfo tci{VK_STRUCTURE_TYPE_DESCRIPTOR_UPDATE_TEMPLATE_CREATE_INFO};
  tci.descriptorUpdateEntryCount = 2;
  tci.pDescriptorUpdateEntries = entries;
  tci.templateType = VK_DESCRIPTOR_UPDATE_TEMPLATE_TYPE_DESCRIPTOR_SET;
  tci.descriptorSetLayout = dsl;
  VkDescriptorUpdateTemplate tmpl;
  ASSERT_EQ(vkCreateDescriptorUpdateTemplate(device, &tci, nullptr, &tmpl), VK_SUCCESS);
  vkUpdateDescriptorSetWithTemplate(device, a, tmpl, &data);
  EXPECT_EQ(at(a, 0, 0), t[3]);
  EXPECT_EQ(at(a, 3, 1), t[2]);
  EXPECT_EQ(at(a, 0, 1), t[0]) << "untouched by the template";

  vkDestroyDescriptorUpdateTemplate(device, tmpl, nullptr);
  vkDestroyDescriptorPool(device, dpool, nullptr);
  vkDestroyDescriptorSetLayout(device, dsl, nullptr);
  for (auto h : t) vkDestroyAccelerationStructureKHR(device, h, nullptr);
  destroy(storage);
}

}  // namespace
}  // namespace serlayer::test
