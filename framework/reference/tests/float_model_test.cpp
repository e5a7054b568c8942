// The error bounds against actual float32 arithmetic: a float implementation of what hardware does (a
// float-computed instance inverse, the object-space ray, Woop et al.'s watertight test, the sphere program
// as procedural.h defines it) on random configurations must stay within every bound the reference claims,
// and must never contradict a decision the reference calls certain.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "framework/reference/instance_space.h"
#include "framework/reference/procedural.h"
#include "framework/reference/triangle.h"

namespace ser {
namespace {

using Vec = std::array<float, 3>;
using Mat = std::array<Vec, 3>;  // rows

// Adjugate inverse in float, as a driver might compute it.
Mat inverseF(const Mat& a) {
  Mat c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      c[j][i] = a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1];  // transpose: adjugate
    }
  const float det = a[0][0] * c[0][0] + a[0][1] * c[1][0] + a[0][2] * c[2][0];
  for (auto& row : c)
    for (float& x : row) x = x / det;
  return c;
}

Vec mulF(const Mat& m, const Vec& v) {
  Vec r;
  for (int i = 0; i < 3; ++i) r[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
  return r;
}

struct FloatRay {
  Vec o, d;
  Mat w;
};

FloatRay objectRayF(const Transform& t, const Ray& ray, bool subtractFirst) {
  Mat a;
  Vec tr;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a[i][j] = t.m[i][j];
    tr[i] = t.m[i][3];
  }
  FloatRay r;
  r.w = inverseF(a);
  const Vec o{ray.origin.x, ray.origin.y, ray.origin.z}, d{ray.direction.x, ray.direction.y, ray.direction.z};
  if (subtractFirst) {
    r.o = mulF(r.w, {o[0] - tr[0], o[1] - tr[1], o[2] - tr[2]});
  } else {
    const Vec wo = mulF(r.w, o), wt = mulF(r.w, tr);
    r.o = {wo[0] - wt[0], wo[1] - wt[1], wo[2] - wt[2]};
  }
  r.d = mulF(r.w, d);
  return r;
}

struct FloatHit {
  bool hit = false;
  float t = 0, u = 0, v = 0;
  bool front = false;
};

// Woop, Benthin, Wald 2013, in float, without the double-precision fallback for zero edge functions.
FloatHit woop(const FloatRay& r, const std::array<Vec, 3>& vtx) {
  int kz = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(r.d[i]) > std::abs(r.d[kz])) kz = i;
  int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  if (r.d[kz] < 0) std::swap(kx, ky);
  const float sx = r.d[kx] / r.d[kz], sy = r.d[ky] / r.d[kz], sz = 1.0f / r.d[kz];
  std::array<std::array<float, 3>, 3> p;  // sheared x, y and unscaled z per vertex
  for (int i = 0; i < 3; ++i) {
    const float ax = vtx[i][kx] - r.o[kx], ay = vtx[i][ky] - r.o[ky], az = vtx[i][kz] - r.o[kz];
    p[i] = {ax - sx * az, ay - sy * az, az};
  }
  const auto& A = p[0];
  const auto& B = p[1];
  const auto& C = p[2];
  const float U = C[0] * B[1] - C[1] * B[0];
  const float V = A[0] * C[1] - A[1] * C[0];
  const float W = B[0] * A[1] - B[1] * A[0];
  FloatHit h;
  if ((U < 0 || V < 0 || W < 0) && (U > 0 || V > 0 || W > 0)) return h;
  const float det = U + V + W;
  if (det == 0) return h;
  const float T = U * (sz * A[2]) + V * (sz * B[2]) + W * (sz * C[2]);
  h.hit = true;
  h.t = T / det;
  h.u = V / det;
  h.v = W / det;
  h.front = det > 0;  // reference det (d . n) = -|d_kz| * Woop's det: front <=> d . n < 0
  return h;
}

struct Sampler {
  std::mt19937 rng{12345};
  float uniform(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
  Vec vec(float r) { return {uniform(-r, r), uniform(-r, r), uniform(-r, r)}; }
  Transform transform() {
    const Vec axis = vec(1);
    Transform t = Transform::rotation({axis[0] + 1e-3f, axis[1], axis[2]}, uniform(-180, 180));
    t = Transform::scale({uniform(0.5f, 2), uniform(0.5f, 2), uniform(0.5f, 2) * (uniform(0, 1) < 0.3f ? -1 : 1)})
            .then(t)
            .then(Transform::translation({uniform(-10, 10), uniform(-10, 10), uniform(-10, 10)}));
    return t;
  }
};

glm::dvec3 toD(const Vec& v) { return {v[0], v[1], v[2]}; }

TEST(FloatModel, ObjectRayAndInverseStayWithinTheirBounds) {
  Sampler s;
  for (int n = 0; n < 20000; ++n) {
    const Transform t = s.transform();
    Ray ray;
    const Vec o = s.vec(20), d = s.vec(3);
    ray.origin = {o[0], o[1], o[2]};
    ray.direction = {d[0], d[1], d[2]};
    const ObjectRay ref = objectRayFor(t, ray);
    const glm::dmat4x3 wErr = worldToObjectError(ref);
    for (bool subtractFirst : {false, true}) {
      const FloatRay f = objectRayF(t, ray, subtractFirst);
      for (int i = 0; i < 3; ++i) {
        ASSERT_LE(std::abs(f.o[i] - ref.origin[i]), ref.originError) << n;
        ASSERT_LE(std::abs(f.d[i] - ref.direction[i]), ref.directionError) << n;
        for (int j = 0; j < 3; ++j) ASSERT_LE(std::abs(f.w[i][j] - ref.worldToObject.linear[j][i]), wErr[j][i]) << n;
      }
    }
  }
}

TEST(FloatModel, WatertightTriangleStaysWithinItsBoundsAndCertainties) {
  Sampler s;
  int hits = 0, maybes = 0;
  double worstT = 0, worstBary = 0;
  for (int n = 0; n < 40000; ++n) {
    const Transform t = s.transform();
    std::array<Vec, 3> vtx = {s.vec(2), s.vec(2), s.vec(2)};
    // Aim at a point of the triangle's plane; one ray in four exactly at an edge's float midpoint.
    float b1 = s.uniform(-0.2f, 1.2f), b2 = s.uniform(-0.2f, 1.2f);
    if (n % 4 == 0) b1 = 0.5f, b2 = 0.5f;
    glm::dvec3 target = toD(vtx[0]) * double(1 - b1 - b2) + toD(vtx[1]) * double(b1) + toD(vtx[2]) * double(b2);
    const Affine m = affineOf(t);
    const glm::dvec3 worldTarget = applyPoint(m, target);
    const Vec o = s.vec(20);
    Ray ray;
    ray.origin = {o[0], o[1], o[2]};
    ray.direction = glm::vec3(worldTarget - glm::dvec3(ray.origin)) * s.uniform(0.1f, 3);
    const ObjectRay ref = objectRayFor(t, ray);
    std::array<glm::dvec3, 3> dv = {toD(vtx[0]), toD(vtx[1]), toD(vtx[2])};
    const TriangleTest test = testTriangle(ref, dv);
    const Coverage cover = coverage(test);
    for (bool subtractFirst : {false, true}) {
      const FloatHit f = woop(objectRayF(t, ray, subtractFirst), vtx);
      if (cover == Coverage::Hit) { ASSERT_TRUE(f.hit) << "certain hit missed, case " << n; }
      if (cover == Coverage::Miss) { ASSERT_FALSE(f.hit) << "certain miss hit, case " << n; }
      if (cover == Coverage::Maybe) ++maybes;
      if (!f.hit || test.grazing) continue;
      ++hits;
      ASSERT_EQ(f.front, test.det < 0) << n;
      ASSERT_LE(std::abs(f.t - test.t), test.tError) << n;
      ASSERT_LE(std::abs(f.u - test.u), test.baryError) << n;
      ASSERT_LE(std::abs(f.v - test.v), test.baryError) << n;
      worstT = std::max(worstT, std::abs(f.t - test.t) / test.tError);
      worstBary = std::max(worstBary, std::max(std::abs(f.u - test.u), std::abs(f.v - test.v)) / test.baryError);
    }
  }
  EXPECT_GT(hits, 10000);
  EXPECT_GT(maybes, 1000);  // the edge-midpoint rays
  // The bounds are worst cases (mostly the normwise inverse bound, ERROR_ANALYSIS.md 2.1), about 100x the
  // typical error of random configurations; this keeps them from silently growing vacuous.
  EXPECT_GT(worstT, 0.002);
  EXPECT_GT(worstBary, 0.002);
  std::printf("largest error / bound: t %.3f, barycentrics %.3f\n", worstT, worstBary);
}

// procedural.h's sphere program, in float.
struct FloatSphere {
  bool disc = false;
  float t[2] = {0, 0};
  Vec normal[2];
};

FloatSphere sphereF(const FloatRay& r, const Aabb& box) {
  const Vec center{(box.min.x + box.max.x) * 0.5f, (box.min.y + box.max.y) * 0.5f, (box.min.z + box.max.z) * 0.5f};
  const float radius = 0.5f * std::min({box.max.x - box.min.x, box.max.y - box.min.y, box.max.z - box.min.z});
  const Vec oc{r.o[0] - center[0], r.o[1] - center[1], r.o[2] - center[2]};
  const float a = r.d[0] * r.d[0] + r.d[1] * r.d[1] + r.d[2] * r.d[2];
  const float b = oc[0] * r.d[0] + oc[1] * r.d[1] + oc[2] * r.d[2];
  const float c = (oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2]) - radius * radius;
  const float disc = b * b - a * c;
  FloatSphere f;
  if (disc < 0) return f;
  f.disc = true;
  const float sq = std::sqrt(disc);
  f.t[0] = (-b - sq) / a;
  f.t[1] = (-b + sq) / a;
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 3; ++i) f.normal[k][i] = ((r.o[i] + f.t[k] * r.d[i]) - center[i]) / radius;
  return f;
}

TEST(FloatModel, SphereProgramStaysWithinItsBounds) {
  Sampler s;
  int hits = 0;
  for (int n = 0; n < 40000; ++n) {
    const Transform t = s.transform();
    const Vec lo = s.vec(3);
    const Aabb box{{lo[0], lo[1], lo[2]}, {lo[0] + s.uniform(0.1f, 3), lo[1] + s.uniform(0.1f, 3), lo[2] + s.uniform(0.1f, 3)}};
    const glm::dvec3 target = glm::dvec3(box.min) + (glm::dvec3(box.max) - glm::dvec3(box.min)) *
                                                       glm::dvec3(s.uniform(0, 1), s.uniform(0, 1), s.uniform(0, 1));
    const glm::dvec3 worldTarget = applyPoint(affineOf(t), target);
    const Vec o = s.vec(20);
    Ray ray;
    ray.origin = {o[0], o[1], o[2]};
    ray.direction = glm::vec3(worldTarget - glm::dvec3(ray.origin)) * s.uniform(0.1f, 3);
    const ObjectRay ref = objectRayFor(t, ray);
    const SphereTest test = testSphere(ref, box);
    const FloatSphere f = sphereF(objectRayF(t, ray, true), box);
    if (test.discSign == Sign::Positive) { ASSERT_TRUE(f.disc) << n; }
    if (test.discSign == Sign::Negative) { ASSERT_FALSE(f.disc) << n; }
    if (!f.disc || test.discSign == Sign::Negative) continue;
    ++hits;
    for (int k = 0; k < 2; ++k) {
      ASSERT_LE(std::abs(f.t[k] - test.roots[k].t), test.roots[k].tError) << n << " root " << k;
      for (int i = 0; i < 3; ++i)
        ASSERT_LE(std::abs(f.normal[k][i] - test.roots[k].normal[i]), test.roots[k].normalError) << n;
    }
  }
  EXPECT_GT(hits, 10000);
}

}  // namespace
}  // namespace ser
