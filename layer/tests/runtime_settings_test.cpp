// Issue 26 items 5 and 6: the layer's options per instance the Khronos way (VkLayerSettingsCreateInfoEXT,
// vk_layer_settings.txt) and what each mode leaves the application to see; refusals through the application's
// debug messenger.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "runtime_fixture.h"

namespace serlayer::test {
namespace {

constexpr const char* kLayer = "VK_LAYER_SER_emulation";

bool instanceHasLayerSettings() {
  uint32_t n = 0;
  vkEnumerateInstanceExtensionProperties(kLayer, &n, nullptr);
  std::vector<VkExtensionProperties> v(n);
  vkEnumerateInstanceExtensionProperties(kLayer, &n, v.data());
  return std::any_of(v.begin(), v.end(), [](auto& e) { return std::strcmp(e.extensionName, VK_EXT_LAYER_SETTINGS_EXTENSION_NAME) == 0; });
}

// What an application sees of the first physical device of an instance: its extension names, the launch
// limit, and the EXT SER feature and hint as the query fills them (a struct the driver does not know stays 0xEE).
struct Seen {
  std::vector<std::string> extensions;
  uint32_t maxRayDispatchInvocationCount = 0;
  uint32_t serFeature = 0xEE, hint = 0xEE;
  bool operator==(const Seen&) const = default;
};

// An instance with the layer (withLayer) and, when mode is given, VkLayerSettingsCreateInfoEXT setting it.
VkInstance makeInstance(bool withLayer, const char* mode) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_3;
  VkLayerSettingEXT setting{kLayer, "mode", VK_LAYER_SETTING_TYPE_STRING_EXT, 1, &mode};
  VkLayerSettingsCreateInfoEXT settings{VK_STRUCTURE_TYPE_LAYER_SETTINGS_CREATE_INFO_EXT, nullptr, 1, &setting};
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, mode ? &settings : nullptr};
  ici.pApplicationInfo = &app;
  const char* layers[] = {kLayer};
  const char* exts[] = {VK_EXT_LAYER_SETTINGS_EXTENSION_NAME};
  ici.enabledLayerCount = withLayer ? 1 : 0;
  ici.ppEnabledLayerNames = layers;
  ici.enabledExtensionCount = withLayer && mode ? 1 : 0;  // the layer provides it (its manifest)
  ici.ppEnabledExtensionNames = exts;
  VkInstance instance = VK_NULL_HANDLE;
  EXPECT_EQ(vkCreateInstance(&ici, nullptr, &instance), VK_SUCCESS);
  if (instance) volkLoadInstance(instance);
  return instance;
}

Seen seen(VkInstance instance) {
  Seen s;
  uint32_t n = 1;
  VkPhysicalDevice pd = VK_NULL_HANDLE;
  vkEnumeratePhysicalDevices(instance, &n, &pd);
  uint32_t en = 0;
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &en, nullptr);
  std::vector<VkExtensionProperties> v(en);
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &en, v.data());
  for (auto& e : v) s.extensions.push_back(e.extensionName);
  std::sort(s.extensions.begin(), s.extensions.end());
  VkPhysicalDeviceRayTracingInvocationReorderPropertiesEXT ser{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_INVOCATION_REORDER_PROPERTIES_EXT};
  std::memset(&ser.rayTracingInvocationReorderReorderingHint, 0xEE, sizeof ser.rayTracingInvocationReorderReorderingHint);
  VkPhysicalDeviceRayTracingPipelinePropertiesKHR rt{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_PROPERTIES_KHR, &ser};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &rt};
  vkGetPhysicalDeviceProperties2(pd, &p2);
  s.maxRayDispatchInvocationCount = rt.maxRayDispatchInvocationCount;
  s.hint = uint32_t(ser.rayTracingInvocationReorderReorderingHint) & 0xFF;
  VkPhysicalDeviceRayTracingInvocationReorderFeaturesEXT f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_INVOCATION_REORDER_FEATURES_EXT};
  f.rayTracingInvocationReorder = 0xEE;
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f};
  vkGetPhysicalDeviceFeatures2(pd, &f2);
  s.serFeature = f.rayTracingInvocationReorder;
  return s;
}

bool hasSer(const Seen& s) {
  return std::count(s.extensions.begin(), s.extensions.end(), VK_EXT_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME) &&
         std::count(s.extensions.begin(), s.extensions.end(), VK_NV_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME);
}

class Settings : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(volkInitialize(), VK_SUCCESS);
    // The driver as it is, without the layer: what off must leave untouched.
    VkInstance plain = makeInstance(false, nullptr);
    ASSERT_TRUE(plain);
    driver = seen(plain);
    vkDestroyInstance(plain, nullptr);
    ASSERT_FALSE(hasSer(driver)) << "these tests assume a device without native SER (lavapipe)";
  }
  Seen driver;
};

// VK_EXT_layer_settings: the layer lists it (its manifest) and reads the mode from the instance's chain. off is
// pass-through: the extensions, the launch limit and the SER feature and property structs are the driver's
// (README: "off: pass through"); force and auto emulate on a device without native SER (hint NONE).
TEST_F(Settings, ModeFromVkLayerSettingsCreateInfo) {
  EXPECT_TRUE(instanceHasLayerSettings()) << "the layer's manifest lists VK_EXT_layer_settings";
  VkInstance off = makeInstance(true, "off");
  ASSERT_TRUE(off);
  EXPECT_EQ(seen(off), driver) << "mode off changes what the application sees";
  vkDestroyInstance(off, nullptr);
  for (const char* mode : {"force", "auto"}) {
    SCOPED_TRACE(mode);
    VkInstance i = makeInstance(true, mode);
    ASSERT_TRUE(i);
    const Seen s = seen(i);
    EXPECT_TRUE(hasSer(s));
    EXPECT_EQ(s.serFeature, uint32_t(VK_TRUE));
    EXPECT_EQ(s.hint, uint32_t(VK_RAY_TRACING_INVOCATION_REORDER_MODE_NONE_EXT));
    EXPECT_LE(s.maxRayDispatchInvocationCount, driver.maxRayDispatchInvocationCount);
    vkDestroyInstance(i, nullptr);
  }
}

// The indirect_hit_records setting (the selector of vkCmdTraceRaysIndirect2KHR traces: layer/DESIGN.md
// "Indirect2"), from VkLayerSettingsCreateInfoEXT and from the environment: a count outside 1..2^23 is said (stderr)
// and the default kept; a count inside is taken silently. The count's effect: runtime_indirect2_test.
std::string instanceMessages(const uint32_t* records) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_3;
  VkLayerSettingEXT setting{kLayer, "indirect_hit_records", VK_LAYER_SETTING_TYPE_UINT32_EXT, 1, records};
  VkLayerSettingsCreateInfoEXT settings{VK_STRUCTURE_TYPE_LAYER_SETTINGS_CREATE_INFO_EXT, nullptr, 1, &setting};
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, records ? &settings : nullptr};
  ici.pApplicationInfo = &app;
  const char* layers[] = {kLayer};
  const char* exts[] = {VK_EXT_LAYER_SETTINGS_EXTENSION_NAME};
  ici.enabledLayerCount = 1;
  ici.ppEnabledLayerNames = layers;
  ici.enabledExtensionCount = records ? 1 : 0;
  ici.ppEnabledExtensionNames = exts;
  ::testing::internal::CaptureStderr();
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&ici, nullptr, &instance);
  if (instance) {
    volkLoadInstance(instance);
    vkDestroyInstance(instance, nullptr);
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(r, VK_SUCCESS);
  return err;
}

TEST_F(Settings, IndirectHitRecordsOutsideItsRangeIsSaidAndTheDefaultKept) {
  const std::string said = "setting indirect_hit_records: not a record count from 1 to 8388608, using 4096";
  for (const uint32_t bad : {0u, (1u << 23) + 1}) {
    SCOPED_TRACE(bad);
    EXPECT_NE(instanceMessages(&bad).find(said), std::string::npos);
  }
  for (const uint32_t good : {1u, 64u, 1u << 23}) {
    SCOPED_TRACE(good);
    EXPECT_EQ(instanceMessages(&good).find("indirect_hit_records"), std::string::npos);
  }
  if (std::getenv("VK_SER_EMULATION_INDIRECT_HIT_RECORDS")) GTEST_SKIP() << "VK_SER_EMULATION_INDIRECT_HIT_RECORDS is set";
  setenv("VK_SER_EMULATION_INDIRECT_HIT_RECORDS", "0", 1);
  EXPECT_NE(instanceMessages(nullptr).find(said), std::string::npos) << "the environment's value is checked alike";
  unsetenv("VK_SER_EMULATION_INDIRECT_HIT_RECORDS");
}

// vk_layer_settings.txt, found through VK_LAYER_SETTINGS_PATH as the validation layers find theirs.
TEST_F(Settings, ModeFromTheLayerSettingsFile) {
  if (std::getenv("VK_SER_EMULATION")) GTEST_SKIP() << "VK_SER_EMULATION overrides the settings";
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ser_settings_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "vk_layer_settings.txt") << "# issue 26 item 6\nser_emulation.mode = off\n";
  setenv("VK_LAYER_SETTINGS_PATH", (dir / "vk_layer_settings.txt").c_str(), 1);
  VkInstance off = makeInstance(true, nullptr);
  unsetenv("VK_LAYER_SETTINGS_PATH");
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(off);
  EXPECT_EQ(seen(off), driver) << "ser_emulation.mode = off in vk_layer_settings.txt was not applied";
  vkDestroyInstance(off, nullptr);
}

// The settings library's environment variable for the mode (VK_<layer name without VK_LAYER_>_<SETTING>).
TEST_F(Settings, ModeFromTheEnvironment) {
  if (std::getenv("VK_SER_EMULATION")) GTEST_SKIP() << "VK_SER_EMULATION overrides the settings";
  setenv("VK_SER_EMULATION_MODE", "off", 1);
  VkInstance off = makeInstance(true, "force");  // the environment wins over VkLayerSettingsCreateInfoEXT
  unsetenv("VK_SER_EMULATION_MODE");
  ASSERT_TRUE(off);
  EXPECT_EQ(seen(off), driver) << "VK_SER_EMULATION_MODE=off was not applied";
  vkDestroyInstance(off, nullptr);
}

// An application that never enables SER gets the next layer's (or the driver's) own entry points for everything the
// layer would intercept: the same pointers an instance without the layer gives. A device that enables SER gets the
// layer's (so the comparison can fail).
TEST_F(Settings, DeviceWithoutSerGetsTheDriversEntryPoints) {
  const char* names[] = {"vkCreateRayTracingPipelinesKHR", "vkCmdTraceRaysKHR", "vkQueueSubmit", "vkCreatePipelineLayout",
                         "vkCmdBuildAccelerationStructuresKHR", "vkCreateShaderModule", "vkBeginCommandBuffer"};
  auto pointers = [&](bool withLayer, bool ser) {
    VkInstance instance = makeInstance(withLayer, nullptr);
    uint32_t n = 1;
    VkPhysicalDevice pd = VK_NULL_HANDLE;
    vkEnumeratePhysicalDevices(instance, &n, &pd);
    const float prio = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueCount = 1;
    qci.pQueuePriorities = &prio;
    std::vector<const char*> exts = {VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME, VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME,
                                     VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME};
    if (ser) exts.push_back(VK_EXT_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME);
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.enabledExtensionCount = uint32_t(exts.size());
    dci.ppEnabledExtensionNames = exts.data();
    VkDevice device = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateDevice(pd, &dci, nullptr, &device), VK_SUCCESS);
    std::vector<PFN_vkVoidFunction> out;
    for (const char* name : names) out.push_back(vkGetDeviceProcAddr(device, name));
    vkDestroyDevice(device, nullptr);
    vkDestroyInstance(instance, nullptr);
    return out;
  };
  const auto driverOwn = pointers(false, false), plain = pointers(true, false), ser = pointers(true, true);
  for (size_t i = 0; i < std::size(names); ++i) {
    SCOPED_TRACE(names[i]);
    EXPECT_NE(driverOwn[i], nullptr);
    EXPECT_EQ(plain[i], driverOwn[i]) << "a device without SER got the layer's entry point";
    EXPECT_NE(ser[i], driverOwn[i]) << "a device with SER did not get the layer's (the check above cannot tell)";
  }
}

// A refusal reaches the application's VK_EXT_debug_utils messenger (the fixture's), not only stderr.
using Messages = RuntimeTest;
TEST_F(Messages, RefusalGoesToTheDebugMessenger) {
  const char* kSer = R"(#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_shader_invocation_reorder : require
layout(location = 0) rayPayloadEXT vec4 payload;
hitObjectEXT h;
void main() { hitObjectRecordEmptyEXT(h); if (hitObjectIsEmptyEXT(h)) payload = vec4(1.0); })";
  VkDescriptorSetLayout dsl;
  ASSERT_EQ(createOutSetLayout(false, &dsl), VK_SUCCESS);
  VkPipelineLayout layout;
  ASSERT_EQ(createPipelineLayout(dsl, {}, &layout), VK_SUCCESS);
  VkPipeline p = VK_NULL_HANDLE;
  EXPECT_EQ(tryCreatePipeline(layout, {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, compile(kSer, VK_SHADER_STAGE_RAYGEN_BIT_KHR)}},
                              {group(VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR, 0)}, 1, false, &p,
                              VK_PIPELINE_CREATE_RAY_TRACING_SKIP_AABBS_BIT_KHR),
            VK_ERROR_UNKNOWN);
  {
    std::lock_guard lock(messagesMutex);
    ASSERT_EQ(layerMessages.size(), 1u) << "the refusal did not reach the messenger";
    EXPECT_NE(layerMessages[0].find("SKIP_AABBS"), std::string::npos) << layerMessages[0];
  }
  vkDestroyPipelineLayout(device, layout, nullptr);
  vkDestroyDescriptorSetLayout(device, dsl, nullptr);
}

}  // namespace
}  // namespace serlayer::test
