#include "framework/vk/shader_program.h"

namespace ser {

uint32_t addShader(RtPipelineDesc& desc, VkShaderStageFlagBits stage, const std::string& file,
                   const Substitutions& subs) {
  std::string name = file;
  for (const auto& [k, v] : subs) name += (name == file ? " [" : ", ") + k + "=" + v;
  if (!subs.empty()) name += "]";
  return desc.add(stage, compileGlsl(instantiateFile(file, subs), stage, name));
}

}  // namespace ser
