// The layer's options (README, "SER emulation layer"): per instance, through the Khronos layer settings library
// (Vulkan-Utility-Libraries, as the validation layers and Vulkan-ExtensionLayer read theirs), so that
// VkLayerSettingsCreateInfoEXT in the instance's pNext chain, vk_layer_settings.txt (`ser_emulation.mode`,
// `ser_emulation.fast_path`, `ser_emulation.indirect_hit_records`) and the library's environment variables
// (VK_SER_EMULATION_MODE, VK_SER_EMULATION_FAST_PATH, VK_SER_EMULATION_INDIRECT_HIT_RECORDS) all set them, with the library's precedence among them. The older VK_SER_EMULATION
// environment variable still names the mode, and VK_SER_EMULATION_FAST_PATH=0/1 the fast path, over all of them
// (existing scripts keep working).
#include <cstdlib>
#include <cstring>
#include <string>

#include <vulkan/layer/vk_layer_settings.h>

#include "runtime/state.h"

namespace serlayer::rt {

namespace {

constexpr const char* kModeSetting = "mode";
constexpr const char* kFastPathSetting = "fast_path";
constexpr const char* kIndirectHitRecordsSetting = "indirect_hit_records";
constexpr uint32_t kMaxIndirectHitRecords = 1u << 23;  // the selector's instance SBT offsets are 24 bits, 2 a record

bool parseMode(const char* v, Mode& out) {
  if (!v) return false;
  if (!*v || std::strcmp(v, "auto") == 0) out = Mode::Auto;
  else if (std::strcmp(v, "force") == 0) out = Mode::Force;
  else if (std::strcmp(v, "off") == 0) out = Mode::Off;
  else return false;
  return true;
}

void onSettingMessage(const char* setting, const char* message) {
  layerMessage(std::string("setting ") + (setting ? setting : "?") + ": " + (message ? message : ""));
}

}  // namespace

LayerSettings readSettings(const VkInstanceCreateInfo* ci, const VkAllocationCallbacks* alloc) {
  LayerSettings s;
  VkuLayerSettingSet set = VK_NULL_HANDLE;
  if (vkuCreateLayerSettingSet(kLayerName, vkuFindLayerSettingsCreateInfo(ci), alloc, onSettingMessage, &set) ==
      VK_SUCCESS) {
    if (vkuHasLayerSetting(set, kModeSetting)) {
      uint32_t n = 0;
      vkuGetLayerSettingValues(set, kModeSetting, VKU_LAYER_SETTING_TYPE_STRING, &n, nullptr);
      const char* value = nullptr;
      if (n >= 1) {
        n = 1;
        vkuGetLayerSettingValues(set, kModeSetting, VKU_LAYER_SETTING_TYPE_STRING, &n, &value);
      }
      if (!parseMode(value, s.mode))
        layerMessage(std::string("unknown setting mode '") + (value ? value : "") + "' (auto, force or off), using auto");
    }
    if (vkuHasLayerSetting(set, kFastPathSetting)) {
      VkBool32 on = VK_TRUE;
      uint32_t n = 1;
      vkuGetLayerSettingValues(set, kFastPathSetting, VKU_LAYER_SETTING_TYPE_BOOL32, &n, &on);
      s.fastPath = on == VK_TRUE;
    }
    if (vkuHasLayerSetting(set, kIndirectHitRecordsSetting)) {
      uint32_t records = 0, n = 1;
      vkuGetLayerSettingValues(set, kIndirectHitRecordsSetting, VKU_LAYER_SETTING_TYPE_UINT32, &n, &records);
      if (n == 1 && records >= 1 && records <= kMaxIndirectHitRecords) s.indirectHitRecords = records;
      else
        layerMessage("setting indirect_hit_records: not a record count from 1 to " +
                     std::to_string(kMaxIndirectHitRecords) + ", using " + std::to_string(kDefaultIndirectHitRecords));
    }
    vkuDestroyLayerSettingSet(set, alloc);
  }
  // The variable the layer read before the settings library: it keeps its meaning whatever the library's names.
  if (const char* v = std::getenv("VK_SER_EMULATION_FAST_PATH"); v && *v) {
    if (std::strcmp(v, "0") == 0) s.fastPath = false;
    else if (std::strcmp(v, "1") == 0) s.fastPath = true;
    else layerMessage("unknown VK_SER_EMULATION_FAST_PATH value (0 or 1), using 1");
  }
  if (const char* v = std::getenv("VK_SER_EMULATION"); v && *v) {
    Mode m;
    if (parseMode(v, m)) s.mode = m;
    else layerMessage(std::string("unknown VK_SER_EMULATION value '") + v + "', using auto");
  }
  return s;
}

}  // namespace serlayer::rt
