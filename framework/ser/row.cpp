#include "framework/ser/row.h"

#include <memory>

#include "framework/core/session.h"
#include "framework/vk/accel.h"
#include "framework/vk/buffer.h"
#include "framework/vk/descriptors.h"
#include "framework/vk/rt_pipeline.h"
#include "framework/vk/sbt.h"
#include "framework/vk/shader_program.h"

namespace ser {

Scene rowScene(RowGeometry geometry) {
  Scene s;
  s.name = "row";
  Geometry g{Triangles{}, geometry != RowGeometry::NonOpaqueTriangles};
  if (geometry == RowGeometry::Boxes) {
    Aabbs boxes;
    for (uint32_t k = 0; k < kRowPrimitives; ++k) boxes.boxes.push_back({{float(k), 0, 2}, {k + 0.5f, 0.5f, 2.5f}});
    g.shape = boxes;
  } else {
    Triangles t;
    for (uint32_t k = 0; k < kRowPrimitives; ++k) {
      t.vertices.insert(t.vertices.end(), {{float(k), 0, 2}, {k + 0.5f, 0, 2}, {float(k), 0.5f, 2}});
      t.indices.insert(t.indices.end(), {3 * k, 3 * k + 1, 3 * k + 2});
    }
    g.shape = t;
  }
  s.blases.push_back(Blas{{g}});
  Instance in;
  in.transform = Transform::translation({kRowShift, 0, 0});
  in.flags = kInstanceCullDisable;
  s.instances.push_back(in);
  s.hitGroups.push_back({});
  for (uint32_t i = 0; i < kRowRays; ++i) {
    Ray r;
    r.origin = {rowRayHits(i) ? kRowShift + i + 0.125f : -4.0f, 0.125f, 0};
    r.tMax = 100;
    s.rays.push_back(r);
  }
  return s;
}

std::vector<ProbeShader> RowPipeline::shaders() const {
  std::vector<ProbeShader> all = {raygen, miss, closestHit};
  if (anyHit) all.push_back(*anyHit);
  if (intersection) all.push_back(*intersection);
  if (secondMiss) all.push_back(*secondMiss);
  return all;
}

uint32_t rowWord(uint32_t primitive, uint32_t j, bool floatLane) {
  const uint32_t w = pcgHash(primitive * 8u + j);
  return floatLane ? (w & 0x807FFFFFu) | 0x3F000000u : w;
}

namespace {

struct BuiltRow {
  std::shared_ptr<const DescriptorLayout> layout;
  std::unique_ptr<RtPipeline> pipeline;
};

uint32_t add(RtPipelineDesc& desc, const ProbeShader& s) { return addShader(desc, s.stage, s.file, s.subs); }

}  // namespace

std::vector<uint32_t> runRow(Session& session, const FeatureSet& features, const RowPipeline& p,
                             RowGeometry geometry, std::vector<uint32_t> control) {
  std::string id = "row.result." + p.name + "." + std::to_string(static_cast<int>(geometry));
  for (uint32_t c : control) id += "." + std::to_string(c);
  return session.shared<std::vector<uint32_t>>(id, [&] {
    Device& device = session.device(features);
    auto& accel = session.shared<SceneAccel>("row.accel." + std::to_string(static_cast<int>(geometry)),
                                             [&] { return std::make_unique<SceneAccel>(device, rowScene(geometry)); });
    Buffer words(device, sizeof(uint32_t) * kRowWords * kRowRays, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    words.fill(0);
    std::vector<uint32_t> c = control;
    c.resize(kRowControlWords, 0);
    Buffer controlBuffer = makeBuffer(device, std::span<const uint32_t>(c), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    const Bindings bindings =
        Bindings().accelerationStructure(0, accel.tlas()).storageBuffer(1, words).storageBuffer(2, controlBuffer);
    auto& built = session.shared<BuiltRow>("row.pipeline." + p.name, [&] {
      auto b = std::make_unique<BuiltRow>();
      b->layout = std::make_shared<DescriptorLayout>(device, bindings);
      RtPipelineDesc desc;
      desc.raygen.push_back(add(desc, p.raygen));
      desc.miss.push_back(add(desc, p.miss));
      if (p.secondMiss) desc.miss.push_back(add(desc, *p.secondMiss));
      desc.maxRecursionDepth = p.recursionDepth;
      HitGroupDesc hit;
      hit.closestHit = add(desc, p.closestHit);
      if (p.anyHit) hit.anyHit = add(desc, *p.anyHit);
      if (p.intersection) hit.intersection = add(desc, *p.intersection);
      desc.hit.push_back(hit);
      b->pipeline = std::make_unique<RtPipeline>(device, desc, b->layout->pipelineLayout());
      return b;
    });
    DescriptorSet set(device, built.layout, bindings);
    const SbtDesc sbtDesc = p.secondMiss ? SbtDesc{{0, {}}, {{1, {}}, {2, {}}}, {{3, {}}}, {}}
                                         : SbtDesc{{0, {}}, {{1, {}}}, {{2, {}}}, {}};
    Sbt sbt(device, *built.pipeline, sbtDesc);
    device.submit([&](VkCommandBuffer cmd) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, built.pipeline->handle());
      set.bind(cmd);
      traceRays(cmd, sbt, kRowRays);
    });
    return std::make_unique<std::vector<uint32_t>>(words.read<uint32_t>());
  });
}

}  // namespace ser
