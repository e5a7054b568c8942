// The device capabilities a case can require. A case names what it needs; the device is created with
// exactly those extensions and features enabled (and their dependencies), nothing else.
#pragma once

#include <bitset>
#include <string>
#include <vector>

namespace ser {

enum class Feature : unsigned {
  RayTracingPipeline,  // VK_KHR_ray_tracing_pipeline + acceleration structures + buffer device address
  RayQuery,            // VK_KHR_ray_query
  SerExt,              // VK_EXT_ray_tracing_invocation_reorder, feature rayTracingInvocationReorder
  SerNv,               // VK_NV_ray_tracing_invocation_reorder, feature rayTracingInvocationReorder
  PositionFetch,       // VK_KHR_ray_tracing_position_fetch
  MotionBlur,          // VK_NV_ray_tracing_motion_blur
  // VkPhysicalDeviceRayTracingPipelineFeaturesKHR::rayTraversalPrimitiveCulling: pipeline traces of rays with
  // SkipTrianglesKHR / SkipAABBsKHR (raytraversal.adoc, Ray Primitive Culling: "If the
  // rayTraversalPrimitiveCulling or rayQuery features are enabled, the SkipTrianglesKHR and SkipAABBsKHR ray
  // flags can be specified"). Ray queries need no more than RayQuery.
  PrimitiveCulling,
  // VkPhysicalDeviceRayTracingPipelineFeaturesKHR::rayTracingPipelineTraceRaysIndirect: vkCmdTraceRaysIndirectKHR.
  TraceRaysIndirect,
  // VkPhysicalDeviceRayTracingMaintenance1FeaturesKHR::rayTracingPipelineTraceRaysIndirect2 (VK_KHR_ray_tracing_
  // maintenance1): vkCmdTraceRaysIndirect2KHR.
  TraceRaysIndirect2,
  ShaderInt64,
  ShaderFloat64,
  // VkPhysicalDeviceVulkan12Features::vulkanMemoryModel: modules with OpMemoryModel Vulkan (the layer's corpus).
  VulkanMemoryModel,
  Count,
};

inline constexpr unsigned kFeatureCount = static_cast<unsigned>(Feature::Count);

class FeatureSet {
 public:
  FeatureSet() = default;
  FeatureSet(std::initializer_list<Feature> features) {
    for (Feature f : features) add(f);
  }
  FeatureSet& add(Feature f) { bits_.set(static_cast<unsigned>(f)); return *this; }
  bool has(Feature f) const { return bits_.test(static_cast<unsigned>(f)); }
  bool empty() const { return bits_.none(); }
  // True when every feature of `other` is in this set.
  bool contains(const FeatureSet& other) const { return (other.bits_ & ~bits_).none(); }
  FeatureSet operator|(const FeatureSet& o) const { FeatureSet r; r.bits_ = bits_ | o.bits_; return r; }
  bool operator==(const FeatureSet&) const = default;
  unsigned long key() const { return bits_.to_ulong(); }
  std::vector<Feature> list() const;

 private:
  std::bitset<kFeatureCount> bits_;
};

// "VK_EXT_ray_tracing_invocation_reorder", "shaderInt64", ...: how a NotSupported reason names it.
std::string featureName(Feature f);
// The device extensions a feature needs, dependencies included.
std::vector<const char*> featureExtensions(Feature f);

}  // namespace ser
