// The generic scene-capture pipeline (core ray tracing only): closest-hit and miss write every built-in
// of each ray to a CaptureRecord, with the scene's any-hit and intersection programs in place. It is how
// every scene is validated against the reference model, on any driver with ray tracing pipelines.
#pragma once

#include <cstdint>
#include <vector>

#include "framework/reference/hit_record.h"
#include "framework/scene/scene.h"
#include "framework/shader/module.h"

namespace ser {

class Session;

// shaders/capture.glsl (scalar layout).
struct CaptureRecord {
  uint32_t shader;  // kCaptureHit, kCaptureMiss or kCaptureNone
  uint32_t shaderRecord;
  uint32_t instanceId;
  uint32_t instanceCustomIndex;
  uint32_t geometryIndex;
  uint32_t primitiveId;
  uint32_t hitKind;
  uint32_t rayFlags;
  float tMin;
  float tMax;
  float t;
  float worldOrigin[3];
  float worldDirection[3];
  float objectOrigin[3];
  float objectDirection[3];
  float objectToWorld[4][3];  // column-major mat4x3
  float worldToObject[4][3];
  float attributes[4];
};
static_assert(sizeof(CaptureRecord) == 204);
static_assert(offsetof(CaptureRecord, tMin) == 32);
static_assert(offsetof(CaptureRecord, worldOrigin) == 44);
static_assert(offsetof(CaptureRecord, objectToWorld) == 92);
static_assert(offsetof(CaptureRecord, attributes) == 188);

inline constexpr uint32_t kCaptureHit = 1;
inline constexpr uint32_t kCaptureMiss = 2;
inline constexpr uint32_t kCaptureNone = 0xDEAD;  // neither shader ran (SkipClosestHitShader on a hit)

// Traces every ray of `scene` through the capture pipeline on the session's ray tracing device.
std::vector<CaptureRecord> captureScene(Session& session, const Scene& scene);
// Every module the capture pipeline compiles (what a scene case declares).
std::vector<ShaderModule> captureModules();

// The record as the reference model's HitRecord (hit-only fields filled only for hits).
HitRecord toHitRecord(const CaptureRecord& r, bool proceduralAttributes);

}  // namespace ser
