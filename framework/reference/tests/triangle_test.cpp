// Ray-triangle hits: t, barycentrics, facing, flip, mirroring transforms, object-space ray and matrices.
#include <gtest/gtest.h>

#include "framework/reference/trace.h"
#include "scene_builders.h"

namespace ser {
namespace {

using test::downRay;
using test::only;
using test::rightTriangle;
using test::sceneOf;

TEST(Triangle, HitGivesTAndBarycentricsOfVertices1And2) {
  // (0.2, 0.3) = 0.5 v0 + 0.2 v1 + 0.3 v2: Vulkan's barycentrics are the weights of v1 and v2.
  const HitRecord r = only(sceneOf({rightTriangle()}), downRay(0.2f, 0.3f, 2));
  ASSERT_TRUE(r.hit);
  EXPECT_DOUBLE_EQ(r.t, 2.0);
  EXPECT_NEAR(r.attributes[0], 0.2, 1e-7);
  EXPECT_NEAR(r.attributes[1], 0.3, 1e-7);
  EXPECT_EQ(r.attributeCount, 2u);
  EXPECT_TRUE(r.triangle);
  EXPECT_EQ(r.primitiveIndex, 0u);
}

TEST(Triangle, TIsInUnitsOfTheUnnormalizedDirection) {
  Ray ray = downRay(0.2f, 0.3f, 2);
  ray.direction = {0, 0, -4};
  EXPECT_DOUBLE_EQ(only(sceneOf({rightTriangle()}), ray).t, 0.5);
}

TEST(Triangle, CounterClockwiseSeenFromTheRayIsFrontFacing) {
  // Seen from +z the vertices run counter-clockwise: d . n = -1 < 0, ray-space area negative: front.
  EXPECT_EQ(only(sceneOf({rightTriangle()}), downRay(0.2f, 0.3f, 2)).hitKind, kHitKindFrontFacingTriangle);
  Ray up = downRay(0.2f, 0.3f, -2);
  up.direction = {0, 0, 1};
  EXPECT_EQ(only(sceneOf({rightTriangle()}), up).hitKind, kHitKindBackFacingTriangle);
}

TEST(Triangle, FlipFacingReversesTheDetermination) {
  Instance flipped;
  flipped.flags = kInstanceFlipFacing;
  EXPECT_EQ(only(sceneOf({rightTriangle()}, {}, flipped), downRay(0.2f, 0.3f, 2)).hitKind,
            kHitKindBackFacingTriangle);
  Ray up = downRay(0.2f, 0.3f, -2);
  up.direction = {0, 0, 1};
  EXPECT_EQ(only(sceneOf({rightTriangle()}, {}, flipped), up).hitKind, kHitKindFrontFacingTriangle);
}

TEST(Triangle, FacingIsDecidedInObjectSpaceUnderAMirror) {
  // Mirror x: in world space the vertices (0,0,0) (-1,0,0) (0,1,0) run clockwise seen from +z, but the
  // object-space ray sees the object-space triangle counter-clockwise: still front-facing.
  Instance mirror;
  mirror.transform = Transform::scale({-1, 1, 1});
  const HitRecord r = only(sceneOf({rightTriangle()}, {}, mirror), downRay(-0.2f, 0.3f, 2));
  ASSERT_TRUE(r.hit);
  EXPECT_EQ(r.hitKind, kHitKindFrontFacingTriangle);
  EXPECT_NEAR(r.attributes[0], 0.2, 1e-7);
  EXPECT_EQ(r.objectOrigin, glm::dvec3(0.2f, 0.3f, 2));
  // A z mirror keeps the world winding but reverses the object-space direction: back-facing.
  mirror.transform = Transform::scale({1, 1, -1});
  EXPECT_EQ(only(sceneOf({rightTriangle()}, {}, mirror), downRay(0.2f, 0.3f, 2)).hitKind, kHitKindBackFacingTriangle);
}

TEST(Triangle, ObjectSpaceRayAndMatricesFollowTheInstance) {
  // world = 2 obj + (1,2,3). World origin (1.4, 2.6, 7) is object (0.2, 0.3, 2); direction (0,0,-1) is
  // object (0,0,-0.5), so the plane z_obj = 0 is reached at t = 4 (world z = 7 - 4 = 3).
  Instance inst;
  inst.transform = Transform::scale({2, 2, 2}).then(Transform::translation({1, 2, 3}));
  Ray ray;
  ray.origin = {1.4f, 2.6f, 7};
  ray.direction = {0, 0, -1};
  const HitRecord r = only(sceneOf({rightTriangle()}, {}, inst), ray);
  ASSERT_TRUE(r.hit);
  EXPECT_NEAR(r.t, 4.0, 1e-6);
  EXPECT_NEAR(r.objectOrigin.x, 0.2, 1e-6);
  EXPECT_NEAR(r.objectOrigin.y, 0.3, 1e-6);
  EXPECT_DOUBLE_EQ(r.objectOrigin.z, 2.0);
  EXPECT_EQ(r.objectDirection, glm::dvec3(0, 0, -0.5));
  EXPECT_EQ(r.objectToWorld, glm::dmat4x3(2, 0, 0, 0, 2, 0, 0, 0, 2, 1, 2, 3));
  EXPECT_EQ(r.worldToObject, glm::dmat4x3(0.5, 0, 0, 0, 0.5, 0, 0, 0, 0.5, -0.5, -1, -1.5));
}

TEST(Triangle, RotatedInstanceMatricesAreTransposeInverse) {
  Instance inst;
  inst.transform = Transform::rotation({0, 0, 1}, 90);
  Ray ray;  // object (0.2, 0.3) is world (-0.3, 0.2)
  ray.origin = {-0.3f, 0.2f, 1};
  ray.direction = {0, 0, -1};
  const HitRecord r = only(sceneOf({rightTriangle()}, {}, inst), ray);
  ASSERT_TRUE(r.hit);
  EXPECT_NEAR(r.attributes[0], 0.2, 1e-6);
  EXPECT_NEAR(r.attributes[1], 0.3, 1e-6);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.worldToObject[i][j], r.objectToWorld[j][i], 1e-7);
  EXPECT_NEAR(r.objectToWorld[0][1], 1.0, 1e-7);  // column 0 = image of +x = +y
}

TEST(Triangle, IndexedPrimitiveIndexAndCustomIndex) {
  Triangles t;  // two triangles; the second, at z = -1, is primitive 1
  t.vertices = {{0, 0, 5}, {1, 0, 5}, {0, 1, 5}, {0, 0, -1}, {1, 0, -1}, {0, 1, -1}};
  t.indices = {3, 4, 5, 0, 1, 2};  // primitive 0 is the z = -1 one
  Instance inst;
  inst.customIndex = 0x1000031;  // only 24 bits are the custom index
  const HitRecord r = only(sceneOf({Geometry{t}}, {}, inst), downRay(0.2f, 0.3f, 2));
  EXPECT_EQ(r.primitiveIndex, 0u);
  EXPECT_DOUBLE_EQ(r.t, 3.0);
  EXPECT_EQ(r.instanceCustomIndex, 0x31u);
}

TEST(Triangle, RepeatedVertexNeverHits) {
  Triangles t;
  t.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}};
  t.indices = {0, 1, 2};
  EXPECT_FALSE(only(sceneOf({Geometry{t}}), downRay(0.5f, 0, 2)).hit);
}

TEST(Triangle, CollinearDistinctVerticesAreRefused) {
  Triangles t;
  t.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  t.indices = {0, 1, 2};
  EXPECT_THROW(traceReference(sceneOf({Geometry{t}}), downRay(0.5f, 0, 2)), std::invalid_argument);
}

TEST(Triangle, MissOutsideTheEdges) {
  const HitRecord r = only(sceneOf({rightTriangle()}), downRay(0.6f, 0.6f, 2));
  EXPECT_FALSE(r.hit);
}

}  // namespace
}  // namespace ser
