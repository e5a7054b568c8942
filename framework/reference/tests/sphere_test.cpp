// The sphere intersection program (procedural.h) on hand-solved quadratics.
#include <gtest/gtest.h>

#include "framework/reference/trace.h"
#include "framework/scene/builders.h"
#include "scene_builders.h"

namespace ser {
namespace {

using test::hasMiss;
using test::only;
using test::sceneOf;
using test::sphereBoxes;

const HitGroup kSphere{AnyHit::None, IntersectionProgram::Sphere};
// Box [0,4]x[0,2]x[0,2]: center (2,1,1), radius 0.5 * min extent = 1.
const Aabb kBox{{0, 0, 0}, {4, 2, 2}};

Ray ray(glm::vec3 o, glm::vec3 d, float tMin = 0, float tMax = 1e30f) { return makeRay(o, d, tMin, tMax); }

TEST(Sphere, EntryRootWithHitKindZeroAndOutwardNormal) {
  // o = (2,1,10), d = (0,0,-2): a = 4, b = -18, c = 80, disc = 4, t0 = (18 - 2)/4 = 4, t1 = 5.
  const HitRecord r = only(sceneOf({sphereBoxes({kBox})}, kSphere), ray({2, 1, 10}, {0, 0, -2}));
  ASSERT_TRUE(r.hit);
  EXPECT_FALSE(r.triangle);
  EXPECT_DOUBLE_EQ(r.t, 4.0);
  EXPECT_EQ(r.hitKind, 0u);
  EXPECT_EQ(r.attributeCount, 3u);
  EXPECT_DOUBLE_EQ(r.attributes[2], 1.0);
}

TEST(Sphere, OffCenterNormal) {
  // x offset 0.6 from the center: hit at z = 1 + 0.8, t0 = 10 - 1.8 = 8.2, normal (0.6, 0, 0.8).
  const HitRecord r = only(sceneOf({sphereBoxes({kBox})}, kSphere), ray({2.6f, 1, 10}, {0, 0, -1}));
  EXPECT_NEAR(r.t, 8.2, 1e-6);
  EXPECT_NEAR(r.attributes[0], 0.6, 1e-6);
  EXPECT_NEAR(r.attributes[1], 0.0, 1e-12);
  EXPECT_NEAR(r.attributes[2], 0.8, 1e-6);
}

TEST(Sphere, ExitRootWhenTheEntryIsBeforeTMin) {
  // t0 = 8.2 < tMin = 9: the program reports t1 = 9.8 with hit kind 1 and the inward-side normal.
  const HitRecord r = only(sceneOf({sphereBoxes({kBox})}, kSphere), ray({2.6f, 1, 10}, {0, 0, -1}, 9));
  EXPECT_NEAR(r.t, 9.8, 1e-6);
  EXPECT_EQ(r.hitKind, 1u);
  EXPECT_NEAR(r.attributes[2], -0.8, 1e-6);
}

TEST(Sphere, OriginInsideReportsTheExitRoot) {
  const HitRecord r = only(sceneOf({sphereBoxes({kBox})}, kSphere), ray({2, 1, 1}, {1, 0, 0}));
  EXPECT_DOUBLE_EQ(r.t, 1.0);
  EXPECT_EQ(r.hitKind, 1u);
  EXPECT_DOUBLE_EQ(r.attributes[0], 1.0);
}

TEST(Sphere, EntryBeyondTMaxIsAMissNotTheExit) {
  EXPECT_FALSE(only(sceneOf({sphereBoxes({kBox})}, kSphere), ray({2.6f, 1, 10}, {0, 0, -1}, 0, 8)).hit);
}

TEST(Sphere, BoxCornerOutsideTheSphereMisses) {
  EXPECT_FALSE(only(sceneOf({sphereBoxes({kBox})}, kSphere), ray({3.9f, 1.9f, 10}, {0, 0, -1})).hit);
}

TEST(Sphere, TangentRayIsAmbiguous) {
  // x = 3 touches the sphere: disc = 0.
  const RayOutcome o = traceReference(sceneOf({sphereBoxes({kBox})}, kSphere), ray({3, 1, 10}, {0, 0, -1}));
  EXPECT_TRUE(hasMiss(o));
  EXPECT_TRUE(test::hasT(o, 9));
  EXPECT_NE(o.ambiguity.find("grazed"), std::string::npos) << o.ambiguity;
}

TEST(Sphere, EntryRootAtTMinMayReportEitherRoot) {
  // t0 = 8.2 exactly at tMin: either t0 (kind 0) or t1 (kind 1), never nothing.
  const RayOutcome o =
      traceReference(sceneOf({sphereBoxes({kBox})}, kSphere), ray({2.6f, 1, 10}, {0, 0, -1}, 8.2f));
  EXPECT_FALSE(hasMiss(o));
  EXPECT_TRUE(test::contains(o, [](const HitRecord& r) { return r.hitKind == 0; }));
  EXPECT_TRUE(test::contains(o, [](const HitRecord& r) { return r.hitKind == 1; }));
}

TEST(Sphere, OpacityAnyHitAndSkipAabbsApply) {
  HitGroup ignore = kSphere;
  ignore.anyHit = AnyHit::Ignore;
  EXPECT_FALSE(only(sceneOf({sphereBoxes({kBox}, false)}, ignore), ray({2, 1, 10}, {0, 0, -1})).hit);
  EXPECT_TRUE(only(sceneOf({sphereBoxes({kBox}, true)}, ignore), ray({2, 1, 10}, {0, 0, -1})).hit);
  Ray skip = ray({2, 1, 10}, {0, 0, -1});
  skip.flags = kRaySkipAabbs;
  EXPECT_FALSE(only(sceneOf({sphereBoxes({kBox})}, kSphere), skip).hit);
  skip.flags = kRaySkipTriangles;
  EXPECT_TRUE(only(sceneOf({sphereBoxes({kBox})}, kSphere), skip).hit);
}

TEST(Sphere, TransformedInstanceUsesTheObjectSpaceRay) {
  // world = 2 obj + (10, 0, 0): the world ray from (14, 2, 30) down -z is object (2, 1, 15) direction
  // (0, 0, -0.5); object hit at z = 2 after object distance 13, so t = 26; the normal is object-space.
  Instance inst;
  inst.transform = Transform::scale({2, 2, 2}).then(Transform::translation({10, 0, 0}));
  const HitRecord r = only(sceneOf({sphereBoxes({kBox})}, kSphere, inst), ray({14, 2, 30}, {0, 0, -1}));
  EXPECT_NEAR(r.t, 26.0, 1e-5);
  EXPECT_NEAR(r.attributes[2], 1.0, 1e-6);
  EXPECT_EQ(r.objectDirection, glm::dvec3(0, 0, -0.5));
}

TEST(Sphere, AabbWithoutAnIntersectionProgramIsRefused) {
  EXPECT_THROW(traceReference(sceneOf({sphereBoxes({kBox})}), ray({2, 1, 10}, {0, 0, -1})), std::invalid_argument);
}

}  // namespace
}  // namespace ser
