#include "framework/vk/shader_program.h"

namespace ser {

uint32_t addShader(RtPipelineDesc& desc, VkShaderStageFlagBits stage, const std::string& file,
                   const Substitutions& subs) {
  return desc.add(stage, ShaderModule{stage, file, subs}.compile());
}

}  // namespace ser
