// Whether SER runs through VK_LAYER_SER_emulation (layer/), the layer that lowers both SER extensions onto core
// ray tracing. The suite's --ser-emulation: `auto` emulates only on lavapipe without native SER (the embedded
// default device); `on` hides any native SER and emulates on every device; `off` never loads the layer. A driver
// team validating its own SER must never get emulated results by surprise, so no other driver is auto.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "framework/vk/device_info.h"

namespace ser {

enum class SerEmulation { Off, Auto, On };

inline constexpr const char* kSerEmulationLayer = "VK_LAYER_SER_emulation";

std::optional<SerEmulation> parseSerEmulation(std::string_view text);
std::string serEmulationName(SerEmulation e);

// How the layer is loaded: not at all, in its own auto mode (emulate where the device has no SER) or forced
// (native SER hidden). The layer reads VK_SER_EMULATION (layer/DESIGN.md).
enum class EmulationLayer { None, Auto, Force };

// Auto mode's rule, on the device as its driver exposes it (no layer loaded).
bool emulatesByDefault(const DeviceInfo& native);

// Makes the layer's manifest findable (VK_ADD_LAYER_PATH gets the folder `layer` beside the executable, where
// the build and the bundle put it) and sets VK_SER_EMULATION for it. Returns the folder searched.
std::string exposeEmulationLayer(EmulationLayer mode);

}  // namespace ser
