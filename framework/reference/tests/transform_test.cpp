// Transform constructors and composition, checked on points whose images are computed by hand.
#include <gtest/gtest.h>

#include "framework/reference/matrix.h"
#include "framework/scene/scene.h"
#include "scene_builders.h"

namespace ser {
namespace {

glm::dvec3 map(const Transform& t, glm::dvec3 p) { return applyPoint(affineOf(t), p); }

TEST(Transform, TranslationMovesPoints) {
  EXPECT_EQ(map(Transform::translation({1, 2, 3}), {1, 1, 1}), glm::dvec3(2, 3, 4));
}

TEST(Transform, ScaleScalesPerAxis) {
  EXPECT_EQ(map(Transform::scale({2, -1, 0.5f}), {1, 1, 1}), glm::dvec3(2, -1, 0.5));
}

TEST(Transform, RotationIsRightHanded) {
  // 90 degrees about +z takes +x to +y (counter-clockwise seen from +z).
  const glm::dvec3 p = map(Transform::rotation({0, 0, 1}, 90), {1, 0, 0});
  EXPECT_NEAR(p.x, 0, 1e-7);
  EXPECT_NEAR(p.y, 1, 1e-7);
  EXPECT_NEAR(p.z, 0, 1e-7);
  // 90 degrees about +x takes +y to +z.
  const glm::dvec3 q = map(Transform::rotation({1, 0, 0}, 90), {0, 1, 0});
  EXPECT_NEAR(q.z, 1, 1e-7);
}

TEST(Transform, ThenAppliesThisFirst) {
  // scale(2).then(translation(1,2,3)): p -> 2p + (1,2,3), not 2(p + (1,2,3)).
  const Transform t = Transform::scale({2, 2, 2}).then(Transform::translation({1, 2, 3}));
  EXPECT_EQ(map(t, {1, 1, 1}), glm::dvec3(3, 4, 5));
  const Transform u = Transform::translation({1, 2, 3}).then(Transform::scale({2, 2, 2}));
  EXPECT_EQ(map(u, {1, 1, 1}), glm::dvec3(4, 6, 8));
}

TEST(Transform, InverseUndoesTransform) {
  const Transform t = Transform::rotation({0, 1, 0}, 30).then(Transform::translation({4, 5, 6}));
  const Affine a = affineOf(t);
  const glm::dvec3 p(0.3, -2, 7);
  const glm::dvec3 back = applyPoint(inverseOf(a), applyPoint(a, p));
  EXPECT_NEAR(back.x, p.x, 1e-12);
  EXPECT_NEAR(back.y, p.y, 1e-12);
  EXPECT_NEAR(back.z, p.z, 1e-12);
}

TEST(Transform, SingularInstanceTransformIsRejected) {
  EXPECT_THROW(inverseOf(affineOf(Transform::scale({1, 0, 1}))), std::invalid_argument);
}

TEST(Geometry, PrimitiveCountCountsTrianglesAndBoxes) {
  Triangles t;
  t.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  t.indices = {0, 1, 2, 1, 3, 2};
  EXPECT_EQ(Geometry{t}.primitiveCount(), 2u);
  EXPECT_EQ(test::sphereBoxes({{{0, 0, 0}, {1, 1, 1}}, {{2, 2, 2}, {3, 3, 3}}, {{4, 4, 4}, {5, 5, 5}}}).primitiveCount(), 3u);
}

}  // namespace
}  // namespace ser
