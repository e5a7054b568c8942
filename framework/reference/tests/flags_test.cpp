// Culling, opacity, any-hit, masks and index arithmetic of the Ray Traversal chapter.
#include <gtest/gtest.h>

#include "framework/reference/trace.h"
#include "scene_builders.h"

namespace ser {
namespace {

using test::downRay;
using test::only;
using test::rightTriangle;
using test::sceneOf;

Ray flagged(uint32_t flags, float z = 2) {
  Ray r = downRay(0.2f, 0.3f, z);
  r.flags = flags;
  return r;
}

Ray upRay(uint32_t flags = 0) {
  Ray r = downRay(0.2f, 0.3f, -2);
  r.direction = {0, 0, 1};
  r.flags = flags;
  return r;
}

TEST(FaceCulling, CullBackFacingDropsBackHitsOnly) {
  const Scene s = sceneOf({rightTriangle()});
  EXPECT_FALSE(only(s, upRay(kRayCullBackFacingTriangles)).hit);
  EXPECT_TRUE(only(s, flagged(kRayCullBackFacingTriangles)).hit);
}

TEST(FaceCulling, CullFrontFacingDropsFrontHitsOnly) {
  const Scene s = sceneOf({rightTriangle()});
  EXPECT_FALSE(only(s, flagged(kRayCullFrontFacingTriangles)).hit);
  EXPECT_TRUE(only(s, upRay(kRayCullFrontFacingTriangles)).hit);
}

TEST(FaceCulling, CulledNearTriangleRevealsTheFarOne) {
  // The near triangle (z = 1) is front-facing and culled; the far one (z = 0), wound clockwise, is back-facing.
  Triangles far;
  far.vertices = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}};
  far.indices = {0, 1, 2};
  const HitRecord r = only(sceneOf({rightTriangle(1), Geometry{far}}), flagged(kRayCullFrontFacingTriangles));
  ASSERT_TRUE(r.hit);
  EXPECT_EQ(r.geometryIndex, 1u);
  EXPECT_EQ(r.hitKind, kHitKindBackFacingTriangle);
  EXPECT_DOUBLE_EQ(r.t, 2.0);
}

TEST(FaceCulling, CullDisableInstanceIgnoresFacingCulling) {
  Instance inst;
  inst.flags = kInstanceCullDisable;
  EXPECT_TRUE(only(sceneOf({rightTriangle()}, {}, inst), upRay(kRayCullBackFacingTriangles)).hit);
  EXPECT_TRUE(only(sceneOf({rightTriangle()}, {}, inst), flagged(kRayCullFrontFacingTriangles)).hit);
}

TEST(FaceCulling, CullingUsesTheFlippedFacing) {
  Instance inst;
  inst.flags = kInstanceFlipFacing;  // the downward hit becomes back-facing
  EXPECT_FALSE(only(sceneOf({rightTriangle()}, {}, inst), flagged(kRayCullBackFacingTriangles)).hit);
  EXPECT_TRUE(only(sceneOf({rightTriangle()}, {}, inst), flagged(kRayCullFrontFacingTriangles)).hit);
}

const HitGroup kIgnore{AnyHit::Ignore};

TEST(Opacity, NonOpaqueGeometryRunsAnyHit) {
  EXPECT_FALSE(only(sceneOf({rightTriangle(0, false)}, kIgnore), flagged(0)).hit);
  EXPECT_TRUE(only(sceneOf({rightTriangle(0, true)}, kIgnore), flagged(0)).hit);
}

TEST(Opacity, InstanceForceFlagsOverrideTheGeometry) {
  Instance forceOpaque;
  forceOpaque.flags = kInstanceForceOpaque;
  EXPECT_TRUE(only(sceneOf({rightTriangle(0, false)}, kIgnore, forceOpaque), flagged(0)).hit);
  Instance forceNoOpaque;
  forceNoOpaque.flags = kInstanceForceNoOpaque;
  EXPECT_FALSE(only(sceneOf({rightTriangle(0, true)}, kIgnore, forceNoOpaque), flagged(0)).hit);
}

TEST(Opacity, RayFlagsOverrideTheInstance) {
  Instance forceOpaque;
  forceOpaque.flags = kInstanceForceOpaque;
  EXPECT_FALSE(only(sceneOf({rightTriangle(0, true)}, kIgnore, forceOpaque), flagged(kRayNoOpaque)).hit);
  Instance forceNoOpaque;
  forceNoOpaque.flags = kInstanceForceNoOpaque;
  EXPECT_TRUE(only(sceneOf({rightTriangle(0, false)}, kIgnore, forceNoOpaque), flagged(kRayOpaque)).hit);
}

TEST(Opacity, CullOpaqueAndCullNoOpaqueDropByFinalOpacity) {
  EXPECT_FALSE(only(sceneOf({rightTriangle(0, true)}), flagged(kRayCullOpaque)).hit);
  EXPECT_TRUE(only(sceneOf({rightTriangle(0, false)}), flagged(kRayCullOpaque)).hit);
  EXPECT_FALSE(only(sceneOf({rightTriangle(0, false)}), flagged(kRayCullNoOpaque)).hit);
  Instance forceNoOpaque;
  forceNoOpaque.flags = kInstanceForceNoOpaque;  // final opacity: non-opaque
  EXPECT_FALSE(only(sceneOf({rightTriangle(0, true)}, {}, forceNoOpaque), flagged(kRayCullNoOpaque)).hit);
}

TEST(Opacity, ContradictoryForceFlagsAreRefused) {
  Instance both;
  both.flags = kInstanceForceOpaque | kInstanceForceNoOpaque;
  EXPECT_THROW(traceReference(sceneOf({rightTriangle()}, {}, both), flagged(0)), std::invalid_argument);
}

TEST(PrimitiveCulling, SkipTrianglesAndSkipAabbs) {
  Scene s = sceneOf({rightTriangle()});
  EXPECT_FALSE(only(s, flagged(kRaySkipTriangles)).hit);
  EXPECT_TRUE(only(s, flagged(kRaySkipAabbs)).hit);
}

TEST(MaskCulling, OnlyTheLowEightBitsOfTheMasksCount) {
  Instance inst;
  inst.mask = 0x01;
  Ray r = flagged(0);
  r.cullMask = 0x02;
  EXPECT_FALSE(only(sceneOf({rightTriangle()}, {}, inst), r).hit);
  r.cullMask = 0x103;
  EXPECT_TRUE(only(sceneOf({rightTriangle()}, {}, inst), r).hit);
  inst.mask = 0x1F0;
  r.cullMask = 0x10F;  // bit 8 is shared but ignored: 0xF0 & 0x0F == 0
  EXPECT_FALSE(only(sceneOf({rightTriangle()}, {}, inst), r).hit);
}

TEST(Indices, SbtRecordIndexUsesLowFourBitsOfOffsetAndStride) {
  // Geometry 1 is hit: 2 + (0x13 & 0xF) + (0x12 & 0xF) * 1 = 2 + 3 + 2 = 7.
  Scene s = sceneOf({rightTriangle(-5), rightTriangle(0)});
  s.instances[0].sbtOffset = 2;
  s.hitGroups.assign(8, HitGroup{});
  Ray r = flagged(0);
  r.sbtOffset = 0x13;
  r.sbtStride = 0x12;
  const HitRecord h = only(s, r);
  EXPECT_EQ(h.geometryIndex, 1u);
  EXPECT_EQ(h.sbtRecordIndex, 7u);
  s.hitGroups.resize(7);
  EXPECT_THROW(traceReference(s, r), std::out_of_range);
}

TEST(Indices, SbtRecordIndexSelectsTheAnyHitProgram) {
  // Record 1 ignores, record 0 accepts: with stride 0 both geometries use record 0 + sbtOffset.
  Scene s = sceneOf({rightTriangle(0, false)});
  s.hitGroups = {HitGroup{AnyHit::Accept}, HitGroup{AnyHit::Ignore}};
  Ray r = flagged(0);
  EXPECT_TRUE(only(s, r).hit);
  r.sbtOffset = 0x11;  // low four bits: 1
  EXPECT_FALSE(only(s, r).hit);
}

TEST(Indices, MissIndexUsesLowSixteenBits) {
  Ray r = flagged(0);
  r.missIndex = 0x10002;
  r.origin = {5, 5, 2};
  const HitRecord h = only(sceneOf({rightTriangle()}), r);
  EXPECT_FALSE(h.hit);
  EXPECT_EQ(h.missIndex, 2u);
}

TEST(RayValidation, ExclusiveFlagsAndBadIntervalsAreRefused) {
  const Scene s = sceneOf({rightTriangle()});
  EXPECT_THROW(traceReference(s, flagged(kRayOpaque | kRayCullOpaque)), std::invalid_argument);
  EXPECT_THROW(traceReference(s, flagged(kRayCullBackFacingTriangles | kRayCullFrontFacingTriangles)),
               std::invalid_argument);
  EXPECT_THROW(traceReference(s, flagged(kRaySkipTriangles | kRaySkipAabbs)), std::invalid_argument);
  EXPECT_THROW(traceReference(s, flagged(kRaySkipTriangles | kRayCullBackFacingTriangles)), std::invalid_argument);
  Ray r = flagged(0);
  r.tMin = 2;
  r.tMax = 1;
  EXPECT_THROW(traceReference(s, r), std::invalid_argument);
}

}  // namespace
}  // namespace ser
