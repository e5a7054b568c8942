// Closest-hit determination, any-hit outcomes, termination, and the acceptable-outcome sets.
#include <gtest/gtest.h>

#include "framework/reference/trace.h"
#include "scene_builders.h"

namespace ser {
namespace {

using test::downRay;
using test::hasMiss;
using test::hasT;
using test::only;
using test::rightTriangle;
using test::sceneOf;

// Triangles at the given heights, one geometry each, hit groups as given; the ray from z = 10 reaches the
// triangle at height h at t = 10 - h.
Scene stack(std::vector<float> heights, std::vector<HitGroup> groups, bool opaque = false) {
  std::vector<Geometry> g;
  for (float h : heights) g.push_back(rightTriangle(h, opaque));
  Scene s = sceneOf(g);
  s.hitGroups = groups;
  return s;
}

Ray from10(uint32_t flags = 0) {
  Ray r = downRay(0.2f, 0.3f, 10);
  r.flags = flags;
  return r;
}

const HitGroup kAccept{AnyHit::Accept}, kIgnore{AnyHit::Ignore}, kTerminate{AnyHit::Terminate};

TEST(ClosestHit, SmallestTAmongAcceptedCandidates) {
  const HitRecord r = only(stack({1, 5, 3}, {kAccept, kAccept, kAccept}), from10());
  EXPECT_EQ(r.geometryIndex, 1u);
  EXPECT_DOUBLE_EQ(r.t, 5.0);
}

TEST(ClosestHit, IgnoredCandidatesDoNotCount) {
  const HitRecord r = only(stack({1, 5, 3}, {kAccept, kIgnore, kAccept}), from10());
  EXPECT_EQ(r.geometryIndex, 2u);
}

TEST(ClosestHit, TMaxAndTMinBoundTheInterval) {
  Ray r = from10();
  r.tMax = 6;  // t = 5 (geometry 1) is in, nothing nearer
  EXPECT_EQ(only(stack({1, 5, 3}, {kAccept, kAccept, kAccept}), r).geometryIndex, 1u);
  r.tMax = 4.5f;
  EXPECT_FALSE(only(stack({1, 5, 3}, {kAccept, kAccept, kAccept}), r).hit);
  r.tMax = 100;
  r.tMin = 5.5f;  // skips t = 5; t = 7 is next
  EXPECT_EQ(only(stack({1, 5, 3}, {kAccept, kAccept, kAccept}), r).geometryIndex, 2u);
}

TEST(ClosestHit, TExactlyAtTMinOrTMaxIsAmbiguous) {
  // Triangles require tMin < t < tMax, but a float t equal to the bound may come out on either side.
  Ray r = from10();
  r.tMax = 5;
  const RayOutcome atMax = traceReference(stack({5}, {kAccept}), r);
  EXPECT_TRUE(atMax.ambiguous());
  EXPECT_TRUE(hasMiss(atMax));
  EXPECT_TRUE(hasT(atMax, 5));
  EXPECT_NE(atMax.ambiguity.find("tMin/tMax"), std::string::npos) << atMax.ambiguity;
  r.tMax = 100;
  r.tMin = 5;
  const RayOutcome atMin = traceReference(stack({5}, {kAccept}), r);
  EXPECT_TRUE(hasMiss(atMin));
  EXPECT_TRUE(hasT(atMin, 5));
}

TEST(ClosestHit, EqualTMayGoEitherWay) {
  // Two geometries with the same triangle: "If t = tmax, the candidate may be set ... or dropped".
  const RayOutcome o = traceReference(stack({5, 5}, {kAccept, kAccept}), from10());
  ASSERT_EQ(o.acceptable.size(), 2u);
  EXPECT_EQ(o.acceptable[0].geometryIndex, 0u);
  EXPECT_EQ(o.acceptable[1].geometryIndex, 1u);
  EXPECT_FALSE(o.ambiguity.empty());
}

TEST(ClosestHit, NearlyEqualTWithinTheBoundIsAmbiguousOutsideItIsNot) {
  EXPECT_TRUE(traceReference(stack({5, 5.000001f}, {kAccept, kAccept}), from10()).ambiguous());
  EXPECT_FALSE(traceReference(stack({5, 5.01f}, {kAccept, kAccept}), from10()).ambiguous());
}

TEST(Terminate, TerminatingCandidateNearerThanAllOthersIsTheOnlyOutcome) {
  // T at t = 5 precedes the opaque hit at t = 9: whatever the order, T is reached with tMax >= 5.
  const RayOutcome o = traceReference(stack({5, 1}, {kTerminate, kAccept}), from10());
  ASSERT_EQ(o.acceptable.size(), 1u);
  EXPECT_EQ(o.acceptable[0].geometryIndex, 0u);
}

TEST(Terminate, FartherTerminatingCandidateAllowsItselfAndEveryNearerAcceptedOne) {
  // Accepted at t = 5 and 7, terminating at t = 9. Order T first: T. Order (7, T): T's any-hit may still
  // run (it passed candidate determination before tMax shrank) and end traversal with 7 committed.
  const RayOutcome o = traceReference(stack({5, 3, 1}, {kAccept, kAccept, kTerminate}), from10());
  ASSERT_EQ(o.acceptable.size(), 3u);
  EXPECT_DOUBLE_EQ(o.acceptable[0].t, 5.0);  // primary: the exact closest hit
  EXPECT_TRUE(hasT(o, 7));
  EXPECT_TRUE(hasT(o, 9));
  EXPECT_FALSE(hasMiss(o));
}

TEST(Terminate, IgnoredCandidatesStayIgnored) {
  const RayOutcome o = traceReference(stack({5, 1}, {kIgnore, kTerminate}), from10());
  ASSERT_EQ(o.acceptable.size(), 1u);
  EXPECT_DOUBLE_EQ(o.acceptable[0].t, 9.0);
}

TEST(Terminate, OpaqueCandidatesNeverRunAnyHit) {
  // Terminate on an opaque geometry is never invoked: plain closest hit.
  const RayOutcome o = traceReference(stack({5, 1}, {kAccept, kTerminate}, true), from10());
  ASSERT_EQ(o.acceptable.size(), 1u);
  EXPECT_DOUBLE_EQ(o.acceptable[0].t, 5.0);
}

TEST(TerminateOnFirstHit, AnyConfirmedCandidateMayBeFirst) {
  const RayOutcome o = traceReference(stack({5, 3, 1}, {kAccept, kIgnore, kAccept}), from10(kRayTerminateOnFirstHit));
  ASSERT_EQ(o.acceptable.size(), 2u);
  EXPECT_DOUBLE_EQ(o.acceptable[0].t, 5.0);
  EXPECT_TRUE(hasT(o, 9));
  EXPECT_FALSE(hasT(o, 7));  // ignored
  EXPECT_NE(o.ambiguity.find("TerminateOnFirstHit"), std::string::npos);
}

TEST(TerminateOnFirstHit, SingleCandidateIsUnambiguous) {
  EXPECT_FALSE(traceReference(stack({5}, {kAccept}), from10(kRayTerminateOnFirstHit)).ambiguous());
}

TEST(Ambiguity, RayThroughAnEdgeMayHitOrMiss) {
  // (0.5, 0.5) lies on the hypotenuse of the unit right triangle.
  const RayOutcome o = traceReference(sceneOf({rightTriangle()}), downRay(0.5f, 0.5f));
  EXPECT_TRUE(hasMiss(o));
  EXPECT_TRUE(hasT(o, 2));
  EXPECT_NE(o.ambiguity.find("edge or vertex"), std::string::npos) << o.ambiguity;
}

TEST(Ambiguity, RayThroughAVertexMayHitOrMiss) {
  const RayOutcome o = traceReference(sceneOf({rightTriangle()}), downRay(0, 0));
  EXPECT_TRUE(hasMiss(o));
  EXPECT_TRUE(hasT(o, 2));
}

TEST(Ambiguity, RayClearOfTheEdgeIsCertain) {
  EXPECT_FALSE(traceReference(sceneOf({rightTriangle()}), downRay(0.499f, 0.499f)).ambiguous());
  EXPECT_FALSE(traceReference(sceneOf({rightTriangle()}), downRay(0.501f, 0.501f)).ambiguous());
}

TEST(Ambiguity, SharedEdgeHitsOneOfTheTwoTrianglesNeverNeither) {
  // Quad of two triangles sharing the edge (1,0,0)-(0,1,0), traversed in opposite directions.
  Triangles t;
  t.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  t.indices = {0, 1, 2, 1, 3, 2};
  const RayOutcome o = traceReference(sceneOf({Geometry{t}}), downRay(0.5f, 0.5f));
  ASSERT_EQ(o.acceptable.size(), 2u) << o.ambiguity;
  EXPECT_FALSE(hasMiss(o));
  EXPECT_NE(o.acceptable[0].primitiveIndex, o.acceptable[1].primitiveIndex);
}

TEST(Ambiguity, EdgeOfTwoInstancesIsNotWatertight) {
  // The same two triangles in two instances: the guarantee is per instance, so a miss is acceptable.
  Triangles a, b;
  a.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  a.indices = {0, 1, 2};
  b.vertices = {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  b.indices = {0, 1, 2};
  Scene s;
  s.blases = {Blas{{Geometry{a}}}, Blas{{Geometry{b}}}};
  Instance i0, i1;
  i1.blas = 1;
  s.instances = {i0, i1};
  s.hitGroups = {HitGroup{}};
  EXPECT_TRUE(hasMiss(traceReference(s, downRay(0.5f, 0.5f))));
}

TEST(Ambiguity, CulledAlternativeCollapsesToMiss) {
  // On the edge with front faces culled: the only outcome is the miss.
  Ray r = downRay(0.5f, 0.5f);
  r.flags = kRayCullFrontFacingTriangles;
  const RayOutcome o = traceReference(sceneOf({rightTriangle()}), r);
  ASSERT_EQ(o.acceptable.size(), 1u);
  EXPECT_FALSE(o.acceptable[0].hit);
}

}  // namespace
}  // namespace ser
