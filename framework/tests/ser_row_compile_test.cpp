// Every module of the row-scene families (procedural attribute types, SBT record index, trace payload), in
// both dialects, compiles with glslang and passes spirv-val; and the row's closed-form facts hold.
#include <set>

#include <gtest/gtest.h>

#include "framework/ser/row_pipelines.h"
#include "framework/shader/compiler.h"

namespace ser {
namespace {

void expectCompiles(const RowPipeline& p) {
  for (const ProbeShader& s : p.shaders())
    EXPECT_NO_THROW(compileGlsl(instantiateFile(s.file, s.subs), s.stage, s.file)) << s.name();
}

TEST(RowCompile, EveryAttributeTypeInBothDialects) {
  for (std::optional<Dialect> d : {std::optional(Dialect::Ext), std::optional(Dialect::Nv), std::optional<Dialect>()})
    for (const AttributeType& t : attributeTypes()) expectCompiles(attributePipeline(d, t));
}

TEST(RowCompile, TriangleVertexPositionsExtAndCore) {
  expectCompiles(positionsPipeline(Dialect::Ext));
  expectCompiles(positionsPipeline(std::nullopt));
}

TEST(RowCompile, SbtIndexAndTracePayloadInBothDialects) {
  for (Dialect d : {Dialect::Ext, Dialect::Nv}) {
    expectCompiles(sbtIndexPipeline(d));
    expectCompiles(tracePayloadPipeline(d));
  }
  expectCompiles(tracePayloadPipeline(std::nullopt));
}

TEST(RowCompile, QueryProceduralMissSbtIndexAndIncomingPayload) {
  for (QueryProcedural v : {QueryProcedural::Location2, QueryProcedural::SeveralLocations, QueryProcedural::HitKind})
    expectCompiles(queryProceduralPipeline(v));
  for (bool traced : {false, true}) expectCompiles(missSbtIndexPipeline(traced));
  for (Stage stage : {Stage::ClosestHit, Stage::Miss}) expectCompiles(incomingPayloadPipeline(Dialect::Ext, stage));
}

TEST(RowScene, EveryTypeFitsTheMinimumAttributeSizeAndNamesAreUnique) {
  std::set<std::string> names;
  for (const AttributeType& t : attributeTypes()) {
    EXPECT_LE(t.lanes.size() * 4, 32u) << t.name;  // maxRayHitAttributeSize is at least 32
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
  }
}

TEST(RowScene, RayKStartsInsidePrimitiveK) {
  for (RowGeometry g : {RowGeometry::Boxes, RowGeometry::OpaqueTriangles, RowGeometry::NonOpaqueTriangles}) {
    const Scene s = rowScene(g);
    ASSERT_EQ(s.rays.size(), kRowRays);
    ASSERT_EQ(s.blases[0].geometries[0].primitiveCount(), kRowPrimitives);
    for (uint32_t k = 0; k < kRowPrimitives; ++k) {
      const float x = s.rays[k].origin.x - kRowShift - k, y = s.rays[k].origin.y;
      EXPECT_TRUE(x > 0 && y > 0 && x + y < 0.5f) << k;  // inside the triangle, hence inside the box
    }
    for (uint32_t i = kRowPrimitives; i < kRowRays; ++i) EXPECT_LT(s.rays[i].origin.x, 0.0f);
  }
  // A float lane is normal and finite whatever the hash gives.
  for (uint32_t k = 0; k < 64; ++k) {
    const uint32_t w = rowWord(k, 3, true), exponent = (w >> 23) & 0xFF;
    EXPECT_TRUE(exponent == 126 || exponent == 127) << k;
  }
}

}  // namespace
}  // namespace ser
