// The ray-level built-ins a closest-hit or miss shader sees (gl_IncomingRayFlagsEXT, gl_RayTminEXT,
// gl_RayTmaxEXT, gl_WorldRayOriginEXT, gl_WorldRayDirectionEXT): the ray's own arguments, passed through
// unchanged, so compared bit-exact. Used by the scene cases (the shader a trace reaches) and by the hit-object
// execute checks (the shader an execute runs: it must see the ray the object was made with).
#pragma once

#include <optional>

#include "framework/capture/capture.h"
#include "framework/compare/expectations.h"
#include "framework/scene/scene.h"

namespace ser {

// `flags`: what gl_IncomingRayFlagsEXT must be, or nothing where the object was made without flags (NV
// record-hit and record-miss). In closest-hit, tMax must be the hit's own t (gl_HitTEXT); in miss, `missTMax`.
void checkRayBuiltins(Expectations& expect, size_t i, const Ray& ray, const CaptureRecord& r,
                      std::optional<uint32_t> flags, float missTMax);

}  // namespace ser
