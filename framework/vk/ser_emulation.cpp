#include "framework/vk/ser_emulation.h"

#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <filesystem>

namespace ser {

std::optional<SerEmulation> parseSerEmulation(std::string_view text) {
  if (text == "off") return SerEmulation::Off;
  if (text == "auto") return SerEmulation::Auto;
  if (text == "on") return SerEmulation::On;
  return std::nullopt;
}

std::string serEmulationName(SerEmulation e) {
  switch (e) {
    case SerEmulation::Off: return "off";
    case SerEmulation::Auto: return "auto";
    case SerEmulation::On: return "on";
  }
  return "?";
}

bool emulatesByDefault(const DeviceInfo& native) {
  return native.driverId == VK_DRIVER_ID_MESA_LLVMPIPE && native.supported.has(Feature::RayTracingPipeline) &&
         !native.serExt && !native.serNv;
}

std::string exposeEmulationLayer(EmulationLayer mode) {
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  const std::filesystem::path exe = n > 0 ? std::filesystem::path(std::string(self, size_t(n))) : "";
  const std::string folder = (exe.parent_path() / "layer").string();
  const char* before = std::getenv("VK_ADD_LAYER_PATH");
  const std::string path = before && *before ? folder + ":" + before : folder;
  setenv("VK_ADD_LAYER_PATH", path.c_str(), 1);
  setenv("VK_SER_EMULATION", mode == EmulationLayer::Force ? "force" : "auto", 1);
  return folder;
}

}  // namespace ser
