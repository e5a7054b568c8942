// A ray tracing program described as data: the shaders of each role, by template file and substitutions.
// Its key (the names of its modules, in group order) identifies it, so a session builds each program once
// per device whoever asks for it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <volk.h>

#include "framework/shader/templates.h"
#include "framework/vk/rt_pipeline.h"

namespace ser {

// One module: shaders/<file> instantiated with `subs`.
struct Shader {
  VkShaderStageFlagBits stage;
  std::string file;
  Substitutions subs;
  std::string name() const;  // moduleName(file, subs): what ser-mutate and error messages call it
};

struct HitGroupShaders {
  std::optional<Shader> closestHit, anyHit, intersection;  // intersection set: a procedural group
};

// The library scenes' hit groups (framework/capture/scene_program.h): the suite's intersection and any-hit
// programs, combined with these two closest-hit shaders.
struct SceneHitGroups {
  Shader triangleClosestHit, sphereClosestHit;
};

struct RayProgram {
  // Group order: raygen, miss, hitGroups, then the scene's hit groups.
  Shader raygen;
  std::vector<Shader> miss;
  std::vector<HitGroupShaders> hitGroups;
  std::optional<SceneHitGroups> sceneHitGroups;
  uint32_t recursionDepth = 1;

  // Every module of the program, in group order (the scene's intersection and any-hit modules last).
  std::vector<Shader> shaders() const;
  std::string key() const;
  // Compiles every module (shader cache first) into a pipeline description.
  RtPipelineDesc compile() const;
};

}  // namespace ser
