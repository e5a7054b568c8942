// The lavapipe device of the end-to-end programs, opened through VK_LAYER_SER_emulation with the Khronos
// validation layer above it.
#pragma once

#include "framework/vk/device_info.h"

namespace ser {

// Null when the loader has no lavapipe device.
const DeviceInfo* e2eDevice();

}  // namespace ser
