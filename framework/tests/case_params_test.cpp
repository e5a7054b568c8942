// Case names are the serialisation of typed parameters; parameters that would hide a tier-deciding value in a
// label are refused when the family registers.
#include <stdexcept>

#include <gtest/gtest.h>

#include "framework/core/case.h"
#include "framework/scene/library.h"

namespace ser {
namespace {

const Scene* scene(const char* name) { return &sceneNamed(name); }

// The message of the logic_error caseName throws, or "" when it does not throw.
std::string refusal(const CaseParams& p) {
  try {
    caseName(p);
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

TEST(CaseParams, NamesOfEveryShape) {
  EXPECT_EQ(caseName({.dialect = Dialect::Nv, .construct = "trace", .check = "instance_id", .stage = Stage::ClosestHit,
                      .scene = scene("multi_instance")}),
            "ser.nv.trace.instance_id.closest_hit.multi_instance");
  EXPECT_EQ(caseName({.dialect = Dialect::Ext, .family = "reorder.hit_object", .construct = "thread_hint", .hintBits = 16,
                      .check = "per_lane", .scene = scene("mixed_triangles_aabbs")}),
            "ser.ext.reorder.hit_object.thread_hint.bits_16.per_lane.mixed_triangles_aabbs");
  EXPECT_EQ(caseName({.dialect = Dialect::Nv, .family = "reorder.large_launch", .launch = 65536, .check = "per_lane"}),
            "ser.nv.reorder.large_launch.65536.per_lane");
  EXPECT_EQ(caseName({.dialect = Dialect::Nv, .family = "launch_shape", .maxLaunch = true, .check = "wide_x"}),
            "ser.nv.launch_shape.max_launch.wide_x");
  EXPECT_EQ(caseName({.dialect = Dialect::Ext, .family = "reorder.live_state", .check = "int64", .variant = "loop"}),
            "ser.ext.reorder.live_state.int64.loop");
  EXPECT_EQ(caseName({.dialect = Dialect::Ext, .family = "execute_incoming_payload", .stage = Stage::Miss}),
            "ser.ext.execute_incoming_payload.miss");
  EXPECT_EQ(caseName({.family = "query.consistency", .check = "ext_nv_reordering_hint"}),
            "ser.query.consistency.ext_nv_reordering_hint");
  EXPECT_EQ(caseName({.root = Root::Core, .family = "triangle_vertex_positions"}), "core.triangle_vertex_positions");
  EXPECT_EQ(caseName({.root = Root::Scene, .scene = scene("grazing_rays")}), "scene.grazing_rays");
}

TEST(CaseParams, ACaseTakesItsNameAndTierFromThem) {
  const Case c{{.dialect = Dialect::Nv, .construct = "trace", .check = "hit_kind", .stage = Stage::Miss,
                .scene = scene("extreme_values")},
               {}, nullptr, nullptr, nullptr};
  EXPECT_EQ(c.name, "ser.nv.trace.hit_kind.miss.extreme_values");
  EXPECT_EQ(c.tier, Tier::Full);
}

// Each of these would have put the case in the wrong tier: the value sits in a label, where no tier reads it.
TEST(CaseParams, TierDecidingValuesInLabelsAreRefused) {
  const std::string sceneLabel = refusal({.dialect = Dialect::Nv, .construct = "trace", .check = "multi_instance"});
  EXPECT_EQ(sceneLabel, "case ser.nv.trace...: check 'multi_instance': 'multi_instance' is a library scene: give it as "
                        "the scene parameter");
  EXPECT_NE(refusal({.dialect = Dialect::Nv, .construct = "trace", .variant = "closest_hit"}).find("is a stage"),
            std::string::npos);
  EXPECT_NE(refusal({.dialect = Dialect::Ext, .family = "reorder.large_launch", .check = "65536"}).find("is a number"),
            std::string::npos);
  EXPECT_NE(refusal({.dialect = Dialect::Ext, .family = "reorder.miss.thing"}).find("family 'reorder.miss.thing'"),
            std::string::npos);
}

TEST(CaseParams, ACaseNamedByHandIsRefused) {
  const CaseParams p{.dialect = Dialect::Nv, .construct = "trace", .check = "hit_kind", .stage = Stage::ClosestHit,
                     .scene = scene("extreme_values")};
  Case c{p, {}, nullptr, nullptr, nullptr};
  EXPECT_NO_THROW(checkDerived(c));
  c.name = "ser.nv.trace.hit_kind.closest_hit.extreme_values_renamed";
  EXPECT_THROW(checkDerived(c), std::logic_error);
  c.name = caseName(p);
  c.tier = Tier::Smoke;  // Full by its parameters
  EXPECT_THROW(checkDerived(c), std::logic_error);
  Case byHand;
  byHand.name = "ser.nv.trace.hit_kind.closest_hit.extreme_values";
  EXPECT_THROW(checkDerived(byHand), std::logic_error);
}

TEST(CaseParams, MalformedParametersAreRefused) {
  EXPECT_NE(refusal({.root = Root::Core, .dialect = Dialect::Ext, .family = "x"}).find("a dialect outside SER"),
            std::string::npos);
  EXPECT_NE(refusal({.root = Root::Scene, .check = "x", .scene = scene("misses")}).find("by its scene alone"),
            std::string::npos);
  EXPECT_NE(refusal({.root = Root::Scene}).find("by its scene alone"), std::string::npos);
  EXPECT_NE(refusal({.dialect = Dialect::Ext, .check = "HitKind"}).find("not a lower_snake word"), std::string::npos);
  EXPECT_NE(refusal({.dialect = Dialect::Ext, .check = "a.b"}).find("not a lower_snake word"), std::string::npos);
  EXPECT_NE(refusal({.dialect = Dialect::Ext, .family = "a..b"}).find("not a lower_snake word"), std::string::npos);
  EXPECT_NE(refusal({}).find("no parameters"), std::string::npos);
  EXPECT_THROW((Case{{.dialect = Dialect::Nv, .check = "raygen"}, {}, nullptr, nullptr, nullptr}), std::logic_error);
}

}  // namespace
}  // namespace ser
