#include "framework/capture/capture.h"

#include <memory>

#include "framework/capture/scene_program.h"
#include "framework/core/session.h"
#include "framework/vk/accel.h"
#include "framework/vk/descriptors.h"
#include "framework/vk/sbt.h"
#include "framework/vk/shader_layout.h"
#include "framework/vk/shader_program.h"

namespace ser {

namespace {

// One pipeline serves every scene (lavapipe JIT-compiles each pipeline as one big shader, so they are
// expensive): raygen, one miss shader, and the scene hit groups of scene_program.h.
struct CapturePipeline {
  std::shared_ptr<const DescriptorLayout> layout;
  std::unique_ptr<RtPipeline> pipeline;
};

// Layout of the capture shaders: 0 TLAS, 1 rays, 2 records, 3 box table, 4 boxes.
Bindings captureBindings(VkAccelerationStructureKHR tlas, const Buffer& rays, const Buffer& records,
                         const Buffer& table, const Buffer& boxes) {
  return Bindings()
      .accelerationStructure(0, tlas)
      .storageBuffer(1, rays)
      .storageBuffer(2, records)
      .storageBuffer(3, table)
      .storageBuffer(4, boxes);
}

// Raygen, miss, the triangle and the sphere closest-hit (captureModules adds the scene hit groups' after them).
std::vector<ShaderModule> captureShaders() {
  return {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, "capture.rgen", {}},
          {VK_SHADER_STAGE_MISS_BIT_KHR, "capture.rmiss", {}},
          {VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, "capture_triangle.rchit", {}},
          {VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, "capture_sphere.rchit", {}}};
}

RtPipelineDesc captureDesc() {
  const std::vector<ShaderModule> s = captureShaders();
  RtPipelineDesc d;
  d.raygen.push_back(addShader(d, s[0].stage, s[0].file));
  d.miss.push_back(addShader(d, s[1].stage, s[1].file));
  addSceneHitGroups(d, addShader(d, s[2].stage, s[2].file), addShader(d, s[3].stage, s[3].file));
  return d;
}

}  // namespace

std::vector<ShaderModule> captureModules() {
  std::vector<ShaderModule> modules = captureShaders();
  for (ShaderModule& m : sceneHitGroupModules()) modules.push_back(std::move(m));
  return modules;
}

std::vector<CaptureRecord> captureScene(Session& session, const Scene& scene) {
  Device& device = session.device({Feature::RayTracingPipeline});
  SceneAccel accel(device, scene);
  constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  Buffer rays = makeBuffer(device, std::span<const Ray>(scene.rays), kStorage);
  Buffer records(device, sizeof(CaptureRecord) * std::max<size_t>(scene.rays.size(), 1), kStorage);
  records.fill(0);
  std::vector<Aabb> boxes;
  const std::vector<uint32_t> table = boxTable(scene, boxes);
  Buffer tableBuffer = makeBuffer(device, std::span<const uint32_t>(table), kStorage);
  Buffer boxBuffer = makeBuffer(device, std::span<const Aabb>(boxes), kStorage);
  const Bindings bindings = captureBindings(accel.tlas(), rays, records, tableBuffer, boxBuffer);
  // One layout and pipeline for every scene of the session.
  auto& shared = session.shared<CapturePipeline>("capture.pipeline", [&] {
    auto p = std::make_unique<CapturePipeline>();
    p->layout = std::make_shared<DescriptorLayout>(device, bindings);
    p->pipeline = std::make_unique<RtPipeline>(device, captureDesc(), p->layout->pipelineLayout());
    return p;
  });
  DescriptorSet set(device, shared.layout, bindings);
  const RtPipeline& pipeline = *shared.pipeline;

  Sbt table_(device, pipeline, sceneSbt(scene));

  device.submit([&](VkCommandBuffer cmd) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, pipeline.handle());
    set.bind(cmd);
    traceRays(cmd, table_, static_cast<uint32_t>(scene.rays.size()));
  });
  auto out = records.read<CaptureRecord>();
  out.resize(scene.rays.size());
  return out;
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
  h.objectOrigin = {r.objectOrigin[0], r.objectOrigin[1], r.objectOrigin[2]};
  h.objectDirection = {r.objectDirection[0], r.objectDirection[1], r.objectDirection[2]};
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 3; ++k) {
      h.objectToWorld[c][k] = r.objectToWorld[c][k];
      h.worldToObject[c][k] = r.worldToObject[c][k];
    }
  h.attributeCount = proceduralAttributes ? 3 : 2;
  for (uint32_t i = 0; i < h.attributeCount; ++i) h.attributes[i] = r.attributes[i];
  return h;
}

}  // namespace ser
