// A ray tracing program described as data: the shader modules of each role (framework/shader/module.h).
// Its key (the names of its modules, in group order) identifies it, so a session builds each program once
// per device whoever asks for it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "framework/shader/module.h"
#include "framework/vk/rt_pipeline.h"

namespace ser {

struct HitGroupShaders {
  std::optional<ShaderModule> closestHit, anyHit, intersection;  // intersection set: a procedural group
};

// The library scenes' hit groups (framework/capture/scene_program.h): the suite's intersection and any-hit
// programs, combined with these two closest-hit shaders.
struct SceneHitGroups {
  ShaderModule triangleClosestHit, sphereClosestHit;
};

struct RayProgram {
  // Group order: raygen, miss, hitGroups, then the scene's hit groups.
  ShaderModule raygen;
  std::vector<ShaderModule> miss;
  std::vector<HitGroupShaders> hitGroups;
  std::optional<SceneHitGroups> sceneHitGroups;
  uint32_t recursionDepth = 1;
  bool allowMotion = false;  // RtPipelineDesc::allowMotion

  // Every module of the program, in group order (the scene's intersection and any-hit modules last).
  std::vector<ShaderModule> shaders() const;
  std::string key() const;
  // Compiles every module (shader cache first) into a pipeline description.
  RtPipelineDesc compile() const;
};

}  // namespace ser
