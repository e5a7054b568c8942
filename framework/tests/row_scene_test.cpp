// The row scene's closed-form facts (framework/ser/row.h) and its attribute types' sizes and names.
#include <set>

#include <gtest/gtest.h>

#include "framework/ser/row_pipelines.h"

namespace ser {
namespace {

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
