// The generic scene-capture pipeline (core ray tracing only): closest-hit and miss write every built-in
// of each ray to a CaptureRecord, with the scene's any-hit and intersection programs in place. It is how
// every scene is validated against the reference model, on any driver with ray tracing pipelines.
#pragma once

#include <cstdint>
#include <vector>

#include "framework/reference/hit_record.h"
#include "framework/scene/scene.h"
#include "framework/shader/module.h"
#include "shaders/capture.h"

namespace ser {

class Session;

// CaptureRecord and kCapture*: shaders/capture.h.
static_assert(sizeof(CaptureRecord) == 204);

// Traces every ray of `scene` through the capture pipeline on the session's ray tracing device.
std::vector<CaptureRecord> captureScene(Session& session, const Scene& scene);
// Every module the capture pipeline compiles (what a scene case declares).
std::vector<ShaderModule> captureModules();

// The record as the reference model's HitRecord (hit-only fields filled only for hits).
HitRecord toHitRecord(const CaptureRecord& r, bool proceduralAttributes);

}  // namespace ser
