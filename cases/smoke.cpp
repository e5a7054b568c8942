// core.smoke: the end-to-end path on core ray tracing alone. One triangle, a handful of rays, closest-hit
// and miss write what they see; expected values are derived in closed form below.
#include <glm/geometric.hpp>

#include "framework/compare/expectations.h"
#include "framework/core/case.h"
#include "framework/core/session.h"
#include "framework/vk/accel.h"
#include "framework/vk/descriptors.h"
#include "framework/vk/shader_layout.h"
#include "framework/vk/shader_program.h"
#include "framework/vk/sbt.h"

namespace ser {
namespace {

struct SmokeOutput {  // shaders/smoke.glsl
  uint32_t hit;
  float t;
  uint32_t primitiveId;
  uint32_t missIndex;
  float barycentrics[2];
};
static_assert(sizeof(SmokeOutput) == 24);

// The triangle (0,0,2) (1,0,2) (0,1,2); rays start on z = 0 and go along +z. A ray from (x, y, 0) hits
// when x > 0, y > 0, x + y < 1, at t = 2 with barycentrics (u, v) = (x, y): the point is
// (1-u-v)*v0 + u*v1 + v*v2 = (u, v, 2). The points are at least 0.1 from every edge.
struct SmokeRay {
  float x, y;
  uint32_t missIndex;
};
constexpr SmokeRay kRays[] = {{0.25f, 0.25f, 0}, {0.5f, 0.125f, 1}, {0.125f, 0.75f, 0}, {0.2f, 0.6f, 1},
                              {-0.5f, 0.5f, 0},  {0.75f, 0.75f, 1}, {0.5f, -0.25f, 1}, {2.0f, 2.0f, 0}};

bool hits(const SmokeRay& r) { return r.x > 0 && r.y > 0 && r.x + r.y < 1; }

Scene buildSmokeScene() {
  Scene s;
  s.name = "single_triangle";
  s.smoke = true;
  s.blases.push_back({{Geometry{Triangles{{{0, 0, 2}, {1, 0, 2}, {0, 1, 2}}, {0, 1, 2}}, true}}});
  s.instances.push_back(Instance{});
  s.hitGroups.push_back({});
  s.missCount = 2;
  for (const SmokeRay& r : kRays) {
    Ray ray;
    ray.origin = {r.x, r.y, 0};
    ray.direction = {0, 0, 1};
    ray.tMin = 0.0f;
    ray.tMax = 100.0f;
    ray.missIndex = r.missIndex;
    s.rays.push_back(ray);
  }
  return s;
}

// Static: the case's parameters point at it.
const Scene& smokeScene() {
  static const Scene scene = buildSmokeScene();
  return scene;
}

// Raygen, the two miss records' modules, closest-hit.
std::vector<ShaderModule> smokeModules() {
  return {{VK_SHADER_STAGE_RAYGEN_BIT_KHR, "smoke.rgen", {}},
          {VK_SHADER_STAGE_MISS_BIT_KHR, "smoke.rmiss", {{"MISS_ID", "0"}}},
          {VK_SHADER_STAGE_MISS_BIT_KHR, "smoke.rmiss", {{"MISS_ID", "1"}}},
          {VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, "smoke.rchit", {}}};
}

Result runSmoke(Session& session) {
  Device& device = session.device({Feature::RayTracingPipeline});
  const Scene& scene = smokeScene();
  SceneAccel accel(device, scene);
  Buffer rays = makeBuffer(device, std::span<const Ray>(scene.rays), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  Buffer out(device, sizeof(SmokeOutput) * scene.rays.size(), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  out.fill(0xFF);
  DescriptorSet set(device, Bindings().accelerationStructure(0, accel.tlas()).storageBuffer(1, rays).storageBuffer(2, out));

  const std::vector<ShaderModule> m = smokeModules();
  RtPipelineDesc desc;
  desc.raygen.push_back(addShader(desc, m[0].stage, m[0].file, m[0].subs));
  desc.miss.push_back(addShader(desc, m[1].stage, m[1].file, m[1].subs));
  desc.miss.push_back(addShader(desc, m[2].stage, m[2].file, m[2].subs));
  desc.hit.push_back({addShader(desc, m[3].stage, m[3].file, m[3].subs)});
  RtPipeline pipeline(device, desc, set.pipelineLayout());
  Sbt sbt(device, pipeline, {{0}, {{1}, {2}}, {{3}}, {}});

  device.submit([&](VkCommandBuffer cmd) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, pipeline.handle());
    set.bind(cmd);
    traceRays(cmd, sbt, static_cast<uint32_t>(scene.rays.size()));
  });

  const auto got = out.read<SmokeOutput>();
  Expectations expect;
  for (size_t i = 0; i < std::size(kRays); ++i) {
    const SmokeRay& r = kRays[i];
    const SmokeOutput& g = got[i];
    expect.equal(i, "hit", hits(r) ? 1 : 0, g.hit);
    if (!hits(r)) {
      expect.equal(i, "miss shader", r.missIndex, g.missIndex);
      continue;
    }
    // t and barycentrics: a few float roundings of values near 1 (framework/reference/ERROR_ANALYSIS.md
    // derives the general bound); 1e-5 is far above them and far below any wrong answer here.
    expect.near(i, "t", 2.0, g.t, 1e-5);
    expect.equal(i, "primitive id", 0, g.primitiveId);
    expect.near(i, "barycentric u", r.x, g.barycentrics[0], 1e-5);
    expect.near(i, "barycentric v", r.y, g.barycentrics[1], 1e-5);
  }
  return expect.result();
}

std::vector<Case> smokeFamily() {
  return {Case{{.root = Root::Core, .family = "smoke", .scene = &smokeScene()}, {Feature::RayTracingPipeline}, nullptr,
               smokeModules, runSmoke}};
}

}  // namespace
SER_FAMILY(smokeFamily);
}  // namespace ser
