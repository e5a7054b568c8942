// Rays with SkipTrianglesKHR / SkipAABBsKHR need rayTraversalPrimitiveCulling for a pipeline trace
// (raytraversal.adoc, Ray Primitive Culling: "If the rayTraversalPrimitiveCulling or rayQuery features are
// enabled, the SkipTrianglesKHR and SkipAABBsKHR ray flags can be specified"). The scenes that have such rays,
// the device the session makes, and the NotSupported reason on a device without the feature.
#include <set>

#include <gtest/gtest.h>

#include "framework/scene/library.h"
#include "framework/vk/device_info.h"

namespace ser {
namespace {

TEST(PrimitiveCulling, ExactlyTheScenesWithSkipFlagsNeedIt) {
  std::set<std::string> needing;
  for (const Scene& s : sceneLibrary())
    if (skipsPrimitives(s)) needing.insert(s.name);
  // library.cpp: opacity_flags has a SkipTriangles set, mixed_triangles_aabbs SkipTriangles and SkipAABBs sets.
  EXPECT_EQ(needing, (std::set<std::string>{"mixed_triangles_aabbs", "opacity_flags"}));
}

TEST(PrimitiveCulling, NamedInTheNotSupportedReason) {
  DeviceInfo info;
  info.name = "no culling";
  info.supported = FeatureSet{Feature::RayTracingPipeline, Feature::SerExt};
  const auto reason = info.unsupportedReason({Feature::RayTracingPipeline, Feature::PrimitiveCulling});
  ASSERT_TRUE(reason.has_value());
  EXPECT_EQ(*reason, "rayTraversalPrimitiveCulling not supported by no culling");
}

// The device the session makes: session_test.cpp (SessionTest.PrimitiveCullingEnabledWithRayTracing).

}  // namespace
}  // namespace ser
