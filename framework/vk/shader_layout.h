// Layout checks for every C++ struct that a shader reads or writes (scalar block layout).
#pragma once

#include <cstddef>

#include "framework/scene/scene.h"

namespace ser {

// shaders/ray_input.glsl: struct RayInput.
static_assert(sizeof(Ray) == 52);
static_assert(offsetof(Ray, origin) == 0);
static_assert(offsetof(Ray, tMin) == 12);
static_assert(offsetof(Ray, direction) == 16);
static_assert(offsetof(Ray, tMax) == 28);
static_assert(offsetof(Ray, flags) == 32);
static_assert(offsetof(Ray, cullMask) == 36);
static_assert(offsetof(Ray, sbtOffset) == 40);
static_assert(offsetof(Ray, sbtStride) == 44);
static_assert(offsetof(Ray, missIndex) == 48);

}  // namespace ser
