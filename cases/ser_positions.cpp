// ser.ext.triangle_vertex_positions.<where>: hitObjectGetIntersectionTriangleVertexPositionsEXT on a traced hit
// of the row (hit_object) and gl_HitTriangleVertexPositionsEXT in the closest-hit the object executes
// (executed_closest_hit) must give triangle k's three vertices, bit-exact: the BLAS has no geometry transform,
// so nothing is computed on them. core.triangle_vertex_positions: the closest-hit's view through traceRayEXT,
// on any device with position fetch (lavapipe has it). NV SER has no such getter. Needs
// VK_KHR_ray_tracing_position_fetch.
#include <bit>

#include "framework/compare/expectations.h"
#include "framework/core/case.h"
#include "framework/ser/row_pipelines.h"

namespace ser {
namespace {

Result checkPositions(Session& s, std::optional<Dialect> d, bool executed) {
  FeatureSet f{Feature::RayTracingPipeline, Feature::PositionFetch};
  if (d) f.add(dialectFeature(*d));
  const Scene row = rowScene(RowGeometry::OpaqueTriangles);
  const RowPipeline pipeline = positionsPipeline(d);
  const std::vector<uint32_t> w = runRow(s, f, pipeline, RowGeometry::OpaqueTriangles, {});
  Expectations e("ray");
  for (uint32_t i = 0; i < kRowRays; ++i) {
    const uint32_t* r = &w[i * kRowWords];
    if (!rowRayHits(i)) {
      e.equalHex(i, "payload (the miss shader's marker)", kRowMissMarker, r[3]);
      continue;
    }
    e.equalHex(i, "payload (the closest-hit's marker)", kRowHitMarker | i, r[3]);
    if (d) {
      e.equal(i, "state (IsHit | IsMiss << 1 | IsEmpty << 2)", kStateHit, r[0]);
      e.equal(i, "primitive index", i, r[1]);
    }
    const Triangles& t = row.blases[0].geometries[0].triangles();
    static const char* names[3][3] = {{"v0.x", "v0.y", "v0.z"}, {"v1.x", "v1.y", "v1.z"}, {"v2.x", "v2.y", "v2.z"}};
    for (uint32_t v = 0; v < 3; ++v)
      for (uint32_t c = 0; c < 3; ++c)
        e.equalHex(i, names[v][c], std::bit_cast<uint32_t>(t.vertices[t.indices[3 * i + v]][c]),
                   r[(executed ? 16 : 4) + 3 * v + c]);
  }
  return e.result();
}

std::vector<Case> positionsFamily() {
  const FeatureSet ext{Feature::RayTracingPipeline, Feature::PositionFetch, Feature::SerExt};
  const auto modules = [](std::optional<Dialect> d) -> Case::Modules {
    return [d] { return positionsPipeline(d).shaders(); };
  };
  const CaseParams base{.dialect = Dialect::Ext, .family = "triangle_vertex_positions"};
  CaseParams hitObject = base, executed = base;
  hitObject.check = "hit_object";
  executed.check = "executed_closest_hit";
  return {
      {hitObject, ext, nullptr, modules(Dialect::Ext), [](Session& s) { return checkPositions(s, Dialect::Ext, false); }},
      {executed, ext, nullptr, modules(Dialect::Ext), [](Session& s) { return checkPositions(s, Dialect::Ext, true); }},
      {{.root = Root::Core, .family = "triangle_vertex_positions"}, {Feature::RayTracingPipeline, Feature::PositionFetch},
       nullptr, modules(std::nullopt), [](Session& s) { return checkPositions(s, std::nullopt, true); }},
  };
}

}  // namespace
SER_FAMILY(positionsFamily);
}  // namespace ser
