// The probe compiles out the getters and executed shaders of the object kinds its construction cannot make
// in its stage (constructMakes). A kind the reference expects there would meet no code: these tests keep
// the two views in step on every library scene (the SER cases themselves need an SER device to run).
#include <gtest/gtest.h>

#include "framework/expected/expected_file.h"
#include "framework/scene/library.h"
#include "framework/ser/expectation.h"

namespace ser {
namespace {

constexpr Construct kConstructs[] = {Construct::Trace, Construct::RecordMiss, Construct::RecordEmpty,
                                     Construct::RecordHit, Construct::RecordHitWithIndex, Construct::TraceSetSbtIndex,
                                     Construct::FromQuery, Construct::FromQueryHitKind};

TEST(ConstructKinds, EveryKindTheReferenceExpectsIsCompiledIn) {
  size_t checked = 0;
  for (const Scene& scene : sceneLibrary()) {
    const std::vector<ExpectedRay>& rays = expectedFor(scene).rays;
    for (Construct c : kConstructs) {
      const std::vector<HitInput> inputs = recordHitInputs(scene, rays, c);
      for (Stage stage : {Stage::Raygen, Stage::ClosestHit, Stage::Miss}) {
        const ProbeKey key{Dialect::Nv, c, stage};
        for (size_t i = 0; i < scene.rays.size(); ++i) {
          // Every outcome the reference accepts, as the record the probe would return for it.
          for (const HitRecord& outcome : rays[i].outcome.acceptable) {
            HitObjectRecord got{};
            got.state = outcome.hit ? kStateHit : kStateMiss;
            got.instanceId = outcome.instanceIndex;
            got.geometryIndex = outcome.geometryIndex;
            got.primitiveIndex = outcome.primitiveIndex;
            const RayExpectation x = expectationFor(key, scene, i, rays[i], inputs[i], got);
            if (!x.probed && !x.mayProbe) continue;
            ++checked;
            EXPECT_TRUE(x.kind == ObjectKind::Unknown || constructMakes(key, x.kind))
                << key.name() << " " << scene.name << " ray " << i << ": expects kind " << static_cast<int>(x.kind);
          }
          const ObjectKind certain = certainKind(key, scene.rays[i], rays[i].outcome, inputs[i]);
          EXPECT_TRUE(certain == ObjectKind::Unknown || constructMakes(key, certain)) << key.name() << " " << scene.name;
        }
      }
    }
  }
  EXPECT_GT(checked, 10000u);
}

TEST(ConstructKinds, WhatEachConstructionMakes) {
  const auto makes = [](Construct c, Stage s, ObjectKind k) { return constructMakes({Dialect::Nv, c, s}, k); };
  EXPECT_TRUE(makes(Construct::RecordEmpty, Stage::Raygen, ObjectKind::Empty));
  EXPECT_FALSE(makes(Construct::RecordEmpty, Stage::Raygen, ObjectKind::Hit));
  EXPECT_FALSE(makes(Construct::RecordMiss, Stage::ClosestHit, ObjectKind::Hit));
  EXPECT_TRUE(makes(Construct::RecordHit, Stage::ClosestHit, ObjectKind::Hit));
  EXPECT_FALSE(makes(Construct::RecordHit, Stage::Miss, ObjectKind::Hit));  // no probed ray has a hit to record
  EXPECT_TRUE(makes(Construct::Trace, Stage::Miss, ObjectKind::Hit));       // an ambiguous ray's re-trace may hit
  EXPECT_TRUE(makes(Construct::Trace, Stage::ClosestHit, ObjectKind::Miss));
}

}  // namespace
}  // namespace ser
