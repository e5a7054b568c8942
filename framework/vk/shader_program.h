// Helpers that compile GLSL templates of shaders/ into a pipeline description.
#pragma once

#include <string>

#include "framework/shader/compiler.h"
#include "framework/shader/templates.h"
#include "framework/vk/rt_pipeline.h"

namespace ser {

// Compiles shaders/<file> instantiated with `subs` and adds it to `desc`; returns the module index.
// The module is named "<file> [KEY=value, ...]" (code values as a hash) in error messages and to ser-mutate.
uint32_t addShader(RtPipelineDesc& desc, VkShaderStageFlagBits stage, const std::string& file,
                   const Substitutions& subs = {});

// That name: "<file> [KEY=value, ...]"; a value of several lines, or longer than 32 characters and with a
// space (code) or longer than 64, as "#<xxh32>".
std::string moduleName(const std::string& file, const Substitutions& subs);

}  // namespace ser
