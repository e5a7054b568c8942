// The identity that tells identical cards apart (issue 18: one shard per GPU): the UUID and PCI address as
// the device report prints them and --device takes them, and, on the device present, that selecting by
// either gives back the card the report named.
#include <gtest/gtest.h>

#include "framework/vk/device_info.h"
#include "framework/vk/instance.h"

namespace ser {
namespace {

TEST(DeviceIdentity, UuidIsGroupedHexInByteOrder) {
  const uint8_t uuid[VK_UUID_SIZE] = {0x00, 0x01, 0x0a, 0xff, 0x10, 0x20, 0x30, 0x40,
                                      0x50, 0x60, 0x70, 0x80, 0x90, 0xa0, 0xb0, 0xc0};
  EXPECT_EQ(formatUuid(uuid), "00010aff-1020-3040-5060-708090a0b0c0");
}

TEST(DeviceIdentity, PciAddressIsDomainBusDeviceFunction) {
  EXPECT_EQ(formatPciBus(0, 0x17, 0, 0), "0000:17:00.0");
  EXPECT_EQ(formatPciBus(0x1, 0xab, 0x1f, 7), "0001:ab:1f.7");
}

TEST(DeviceIdentity, SelectingByUuidOrPciAddressGivesThatCard) {
  std::unique_ptr<VulkanInstance> vk;
  try {
    vk = std::make_unique<VulkanInstance>(ValidationMode::Off);
  } catch (const NoDeviceError& e) {
    GTEST_SKIP() << e.what();
  }
  const DeviceInfo& first = vk->select("");
  ASSERT_EQ(first.uuid.size(), 36u);
  EXPECT_EQ(&vk->select(first.uuid), &first);
  std::string upper = first.uuid;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  EXPECT_EQ(&vk->select(upper), &first);
  if (!first.pciBus.empty()) {
    EXPECT_EQ(&vk->select(first.pciBus), &first);
  }
  EXPECT_THROW(vk->select("ffffffff-ffff-ffff-ffff-ffffffffffff"), NoDeviceError);
}

}  // namespace
}  // namespace ser
