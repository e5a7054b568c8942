#include "framework/capture/scene_program.h"

#include <cstring>

#include "framework/vk/shader_program.h"

namespace ser {

namespace {

constexpr AnyHit kAnyHits[] = {AnyHit::None, AnyHit::Accept, AnyHit::Ignore, AnyHit::Terminate};
constexpr IntersectionProgram kPrograms[] = {IntersectionProgram::None, IntersectionProgram::Sphere};

uint32_t hitGroupIndex(const HitGroup& g) {
  return 2 + static_cast<uint32_t>(g.intersection) * 4 + static_cast<uint32_t>(g.anyHit);
}

const char* anyHitFile(AnyHit a) {
  switch (a) {
    case AnyHit::Accept: return "anyhit_accept.rahit";
    case AnyHit::Ignore: return "anyhit_ignore.rahit";
    case AnyHit::Terminate: return "anyhit_terminate.rahit";
    case AnyHit::None: break;
  }
  return nullptr;
}

std::vector<uint8_t> recordId(uint32_t id) {
  std::vector<uint8_t> data(4);
  std::memcpy(data.data(), &id, 4);
  return data;
}

}  // namespace

std::vector<ShaderModule> sceneHitGroupModules() {
  std::vector<ShaderModule> modules = {{VK_SHADER_STAGE_INTERSECTION_BIT_KHR, "intersection_sphere.rint", {}}};
  for (AnyHit a : kAnyHits)
    if (anyHitFile(a)) modules.push_back({VK_SHADER_STAGE_ANY_HIT_BIT_KHR, anyHitFile(a), {}});
  return modules;
}

void addSceneHitGroups(RtPipelineDesc& d, uint32_t triangleHit, uint32_t sphereHit) {
  // sceneHitGroupModules(): the intersection program, then the any-hit programs in kAnyHits order.
  std::vector<uint32_t> modules;
  for (const ShaderModule& m : sceneHitGroupModules()) modules.push_back(addShader(d, m.stage, m.file, m.subs));
  for (IntersectionProgram p : kPrograms)
    for (AnyHit a : kAnyHits) {
      HitGroupDesc g;
      g.closestHit = p == IntersectionProgram::Sphere ? sphereHit : triangleHit;
      g.intersection = p == IntersectionProgram::Sphere ? modules[0] : kNoShader;
      g.anyHit = a == AnyHit::None ? kNoShader : modules[static_cast<uint32_t>(a)];
      d.hit.push_back(g);
    }
}

SbtDesc sceneSbt(const Scene& scene) {
  SbtDesc sbt;
  sbt.raygen = {0, {}};
  for (uint32_t m = 0; m < scene.missCount; ++m) sbt.miss.push_back({1, recordId(m)});
  for (uint32_t h = 0; h < scene.hitGroups.size(); ++h)
    sbt.hit.push_back({hitGroupIndex(scene.hitGroups[h]), recordId(h)});
  return sbt;
}

std::vector<uint32_t> boxTable(const Scene& scene, std::vector<Aabb>& boxes) {
  std::vector<uint32_t> blasFirstGeometry, geometryFirstBox;
  for (const Blas& b : scene.blases) {
    blasFirstGeometry.push_back(static_cast<uint32_t>(geometryFirstBox.size()));
    for (const Geometry& g : b.geometries) {
      geometryFirstBox.push_back(static_cast<uint32_t>(boxes.size()));
      if (!g.isTriangles()) boxes.insert(boxes.end(), g.aabbs().boxes.begin(), g.aabbs().boxes.end());
    }
  }
  std::vector<uint32_t> table = {static_cast<uint32_t>(scene.instances.size())};
  for (const Instance& in : scene.instances) table.push_back(blasFirstGeometry.at(in.blas));
  table.insert(table.end(), geometryFirstBox.begin(), geometryFirstBox.end());
  return table;
}

std::vector<BufferSpec> sceneInputs(const Scene& scene) {
  std::vector<Aabb> boxes;
  const std::vector<uint32_t> table = boxTable(scene, boxes);
  return {BufferSpec::input(1, scene.rays), BufferSpec::input(3, table), BufferSpec::input(4, boxes)};
}

}  // namespace ser
