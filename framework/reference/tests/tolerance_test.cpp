// The tolerances' size on simple cases, and the comparator's verdicts and messages (including cases that
// must fail).
#include <cmath>

#include <gtest/gtest.h>

#include "framework/reference/tolerance.h"
#include "framework/reference/trace.h"
#include "scene_builders.h"

namespace ser {
namespace {

using test::downRay;
using test::rightTriangle;
using test::sceneOf;

struct Fixture {
  Scene scene = sceneOf({rightTriangle()});
  Ray ray = downRay(0.2f, 0.3f, 2);
  HitRecord expected = traceReference(scene, ray).acceptable.at(0);
  Tolerances tol = tolerancesFor(scene, ray, expected);
};

TEST(Tolerances, SimpleHitBoundsAreSmallButNotZero) {
  const Fixture f;
  // t = 2 from a float32 pipeline: above one ulp of 2 (2^-22), far below 1e-4.
  EXPECT_GT(f.tol.t, 0x1p-22);
  EXPECT_LT(f.tol.t, 1e-4);
  EXPECT_GT(f.tol.attributes[0], 0x1p-24);
  EXPECT_LT(f.tol.attributes[0], 1e-4);
  // Identity transform: kappa = 1, the object ray is off by a few roundings of |o| = 2 at most.
  EXPECT_GT(f.tol.objectOrigin.x, 0);
  EXPECT_LT(f.tol.objectOrigin.x, 1e-5);
  EXPECT_LT(f.tol.worldToObject[0][0], 1e-5);
}

TEST(Tolerances, BoundsGrowWithDistanceFromTheOrigin) {
  // The same relative configuration 1000 units away: the t bound grows with the magnitudes involved.
  Scene far = sceneOf({rightTriangle()}, {}, Instance{Transform::translation({1000, 0, 0})});
  const Ray ray = downRay(1000.2f, 0.3f, 2);
  const HitRecord e = traceReference(far, ray).acceptable.at(0);
  ASSERT_TRUE(e.hit);
  EXPECT_GT(tolerancesFor(far, ray, e).t, 100 * Fixture().tol.t);
}

TEST(Matches, AcceptsAOneUlpDifference) {
  const Fixture f;
  HitRecord got = f.expected;
  got.t = std::nextafter(float(f.expected.t), 3.0f);
  got.attributes[0] = std::nextafter(float(f.expected.attributes[0]), 1.0f);
  std::string why;
  EXPECT_TRUE(matches(f.expected, got, f.tol, &why)) << why;
}

TEST(Matches, RejectsAWrongTWithAnExactMessage) {
  const Fixture f;
  HitRecord got = f.expected;
  got.t = 2.5;
  std::string why;
  EXPECT_FALSE(matches(f.expected, got, f.tol, &why));
  EXPECT_EQ(why.rfind("t: expected 2, got 2.5 (tolerance ", 0), 0u) << why;
}

TEST(Matches, IntegerFieldsAreExact) {
  const Fixture f;
  HitRecord got = f.expected;
  got.hitKind = kHitKindBackFacingTriangle;
  got.sbtRecordIndex = 3;
  std::string why;
  EXPECT_FALSE(matches(f.expected, got, f.tol, &why));
  EXPECT_EQ(why, "hit_kind: expected 254, got 255 (tolerance 0); sbt_record_index: expected 0, got 3 (tolerance 0)");
}

TEST(Matches, SwappedBarycentricsFail) {
  const Fixture f;
  HitRecord got = f.expected;
  std::swap(got.attributes[0], got.attributes[1]);
  EXPECT_FALSE(matches(f.expected, got, f.tol, nullptr));
}

TEST(Matches, TransposedMatrixFails) {
  Scene s = sceneOf({rightTriangle()}, {}, Instance{Transform::rotation({0, 0, 1}, 30)});
  const Ray ray = downRay(0.1f, 0.3f, 2);
  const HitRecord e = traceReference(s, ray).acceptable.at(0);
  ASSERT_TRUE(e.hit);
  HitRecord got = e;
  got.worldToObject = e.objectToWorld;  // for a rotation, the inverse is the transpose: swapping is wrong
  EXPECT_FALSE(matches(e, got, tolerancesFor(s, ray, e), nullptr));
}

TEST(Matches, MissesCompareTheMissIndex) {
  HitRecord e, g;
  e.missIndex = 2;
  g.missIndex = 3;
  std::string why;
  EXPECT_FALSE(matches(e, g, Tolerances{}, &why));
  EXPECT_EQ(why, "miss_index: expected 2, got 3 (tolerance 0)");
  g.missIndex = 2;
  EXPECT_TRUE(matches(e, g, Tolerances{}, &why));
  g.hit = true;
  EXPECT_FALSE(matches(e, g, Tolerances{}, &why));
  EXPECT_EQ(why, "hit: expected 0, got 1 (tolerance 0)");
}

TEST(MatchesAny, EdgeRayAcceptsTheMissAndTheHitButNotAnotherPrimitive) {
  const Scene s = sceneOf({rightTriangle()});
  const Ray ray = downRay(0.5f, 0.5f);
  const RayOutcome o = traceReference(s, ray);
  HitRecord miss;
  EXPECT_TRUE(matchesAny(s, ray, o, miss, nullptr));
  HitRecord wrong = o.acceptable[0].hit ? o.acceptable[0] : o.acceptable[1];
  EXPECT_TRUE(matchesAny(s, ray, o, wrong, nullptr));
  wrong.primitiveIndex = 1;
  std::string why;
  EXPECT_FALSE(matchesAny(s, ray, o, wrong, &why));
  EXPECT_NE(why.find("outcome 1"), std::string::npos) << why;
}

}  // namespace
}  // namespace ser
