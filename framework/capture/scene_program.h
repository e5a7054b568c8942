// What every pipeline that traces a library scene shares: the hit groups implementing Scene::hitGroups,
// the SBT records (each carrying its own index as shader-record data, so shaders can report which record
// ran), and the box table the sphere intersection program reads.
//
// Group numbering: 0 raygen, 1 miss, then 2 + 4 * program + anyHit for every (IntersectionProgram, AnyHit).
#pragma once

#include <cstdint>
#include <vector>

#include "framework/engine/ray_dispatch.h"
#include "framework/engine/ray_program.h"
#include "framework/scene/scene.h"
#include "framework/shader/module.h"
#include "framework/vk/rt_pipeline.h"
#include "framework/vk/sbt.h"

namespace ser {

// The intersection and any-hit modules of those hit groups: the sphere intersection first, then one any-hit
// per AnyHit program (Accept, Ignore, Terminate).
std::vector<ShaderModule> sceneHitGroupModules();
// Adds those modules and the eight hit groups (after the caller's raygen and miss).
void addSceneHitGroups(RtPipelineDesc& desc, uint32_t triangleClosestHit, uint32_t sphereClosestHit);
// Raygen record, one miss record per Scene::missCount, one hit record per Scene::hitGroups entry.
SbtDesc sceneSbt(const Scene& scene);
// shaders/intersection_sphere.rint: table[0] = instance count n, table[1 + instance] = first geometry of
// its BLAS, table[1 + n + geometry] = first box of that geometry in `boxes` (filled here).
std::vector<uint32_t> boxTable(const Scene& scene, std::vector<Aabb>& boxes);
// The scene's inputs at the bindings every scene program shares (shaders/capture.rgen, ser_probe.glsl):
// 1 rays, 3 the box table, 4 the boxes.
std::vector<BufferSpec> sceneInputs(const Scene& scene);

}  // namespace ser
