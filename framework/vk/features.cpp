#include "framework/vk/features.h"

#include <volk.h>

namespace ser {

std::vector<Feature> FeatureSet::list() const {
  std::vector<Feature> out;
  for (unsigned i = 0; i < kFeatureCount; ++i)
    if (bits_.test(i)) out.push_back(static_cast<Feature>(i));
  return out;
}

std::string featureName(Feature f) {
  switch (f) {
    case Feature::RayTracingPipeline: return VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME;
    case Feature::RayQuery: return VK_KHR_RAY_QUERY_EXTENSION_NAME;
    case Feature::SerExt: return VK_EXT_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME;
    case Feature::SerNv: return VK_NV_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME;
    case Feature::PositionFetch: return VK_KHR_RAY_TRACING_POSITION_FETCH_EXTENSION_NAME;
    case Feature::MotionBlur: return VK_NV_RAY_TRACING_MOTION_BLUR_EXTENSION_NAME;
    case Feature::PrimitiveCulling: return "rayTraversalPrimitiveCulling";
    case Feature::TraceRaysIndirect: return "rayTracingPipelineTraceRaysIndirect";
    case Feature::TraceRaysIndirect2: return "rayTracingPipelineTraceRaysIndirect2";
    case Feature::ShaderInt64: return "shaderInt64";
    case Feature::ShaderFloat64: return "shaderFloat64";
    case Feature::VulkanMemoryModel: return "vulkanMemoryModel";
    case Feature::Count: break;
  }
  return "?";
}

std::vector<const char*> featureExtensions(Feature f) {
  // Ray queries and everything SER need acceleration structures, which need deferred host operations.
  const std::vector<const char*> as = {VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME,
                                       VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME};
  auto with = [&](std::initializer_list<const char*> extra) {
    std::vector<const char*> v = as;
    v.insert(v.end(), extra);
    return v;
  };
  switch (f) {
    case Feature::RayTracingPipeline:
    case Feature::PrimitiveCulling:
    case Feature::TraceRaysIndirect: return with({VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME});
    case Feature::TraceRaysIndirect2:
      return with({VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME, VK_KHR_RAY_TRACING_MAINTENANCE_1_EXTENSION_NAME});
    case Feature::RayQuery: return with({VK_KHR_RAY_QUERY_EXTENSION_NAME});
    case Feature::SerExt:
      return with({VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME,
                   VK_EXT_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME});
    case Feature::SerNv:
      return with({VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME,
                   VK_NV_RAY_TRACING_INVOCATION_REORDER_EXTENSION_NAME});
    case Feature::PositionFetch: return with({VK_KHR_RAY_TRACING_POSITION_FETCH_EXTENSION_NAME});
    case Feature::MotionBlur:
      return with({VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME, VK_NV_RAY_TRACING_MOTION_BLUR_EXTENSION_NAME});
    case Feature::ShaderInt64:
    case Feature::ShaderFloat64:
    case Feature::VulkanMemoryModel:
    case Feature::Count: break;
  }
  return {};
}

}  // namespace ser
