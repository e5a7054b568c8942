#include "framework/capture/capture.h"

#include "framework/capture/scene_program.h"
#include "framework/engine/ray_dispatch.h"

namespace ser {

namespace {

// One program serves every scene (lavapipe JIT-compiles each pipeline as one big shader, so they are
// expensive): raygen, one miss shader, and the scene hit groups of scene_program.h.
RayProgram captureProgram() {
  RayProgram p;
  p.raygen = {VK_SHADER_STAGE_RAYGEN_BIT_KHR, "capture.rgen", {}};
  p.miss = {{VK_SHADER_STAGE_MISS_BIT_KHR, "capture.rmiss", {}}};
  p.sceneHitGroups = SceneHitGroups{{VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, "capture_triangle.rchit", {}},
                                    {VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, "capture_sphere.rchit", {}}};
  return p;
}

}  // namespace

std::vector<ShaderModule> captureModules() { return captureProgram().shaders(); }

std::vector<CaptureRecord> captureScene(Session& session, const Scene& scene) {
  // Bindings: 0 TLAS, 1 rays, 2 records, 3 box table, 4 boxes.
  RayDispatch d;
  d.features = {Feature::RayTracingPipeline};
  d.program = captureProgram();
  d.scene = &scene;
  d.buffers = sceneInputs(scene);
  d.buffers.push_back(BufferSpec::output(2, sizeof(CaptureRecord) * scene.rays.size()));
  d.sbt = sceneSbtFor(d.program, scene);
  d.launch.width = static_cast<uint32_t>(scene.rays.size());
  return dispatch(session, d).read<CaptureRecord>(2, scene.rays.size());
}

HitRecord toHitRecord(const CaptureRecord& r, bool proceduralAttributes) {
  HitRecord h;
  h.hit = r.shader == kCaptureHit;
  if (!h.hit) {
    h.missIndex = r.shaderRecord;
    return h;
  }
  h.t = r.t;
  h.instanceIndex = r.instanceId;
  h.instanceCustomIndex = r.instanceCustomIndex;
  h.geometryIndex = r.geometryIndex;
  h.primitiveIndex = r.primitiveId;
  h.hitKind = r.hitKind;
  h.sbtRecordIndex = r.shaderRecord;
  h.triangle = !proceduralAttributes;
  h.objectOrigin = glm::dvec3(r.objectOrigin);
  h.objectDirection = glm::dvec3(r.objectDirection);
  h.objectToWorld = glm::dmat4x3(r.objectToWorld);
  h.worldToObject = glm::dmat4x3(r.worldToObject);
  h.attributeCount = proceduralAttributes ? 3 : 2;
  for (uint32_t i = 0; i < h.attributeCount; ++i) h.attributes[i] = r.attributes[i];
  return h;
}

}  // namespace ser
