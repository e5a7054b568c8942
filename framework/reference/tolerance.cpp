#include "framework/reference/tolerance.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "framework/reference/instance_space.h"
#include "framework/reference/procedural.h"
#include "framework/reference/triangle.h"

namespace ser {

Tolerances tolerancesFor(const Scene& scene, const Ray& ray, const HitRecord& expected) {
  Tolerances tol;
  if (!expected.hit) return tol;
  const Instance& instance = scene.instances.at(expected.instanceIndex);
  const Geometry& geometry = scene.blases.at(instance.blas).geometries.at(expected.geometryIndex);
  const ObjectRay objectRay = objectRayFor(instance.transform, ray);
  tol.objectOrigin = glm::dvec3(objectRay.originError);
  tol.objectDirection = glm::dvec3(objectRay.directionError);
  tol.objectToWorld = objectToWorldError(objectRay);
  tol.worldToObject = worldToObjectError(objectRay);
  if (geometry.isTriangles()) {
    const Triangles& tris = geometry.triangles();
    if (tris.transform) throw std::invalid_argument("the reference model does not trace geometry transforms");
    const uint32_t p = expected.primitiveIndex;
    if (3 * size_t(p) + 2 >= tris.indices.size()) throw std::out_of_range("primitive index outside the geometry");
    const TriangleTest test = testTriangle(objectRay, {glm::dvec3(tris.vertices.at(tris.indices[3 * p])),
                                                       glm::dvec3(tris.vertices.at(tris.indices[3 * p + 1])),
                                                       glm::dvec3(tris.vertices.at(tris.indices[3 * p + 2]))});
    tol.t = test.tError;
    tol.attributes = {test.baryError, test.baryError, 0, 0};
  } else {
    const SphereTest test = testSphere(objectRay, geometry.aabbs().boxes.at(expected.primitiveIndex));
    const SphereRoot& root = test.roots.at(expected.hitKind == 0 ? 0 : 1);
    tol.t = root.tError;
    tol.attributes = {root.normalError, root.normalError, root.normalError, 0};
  }
  return tol;
}

namespace {

class Mismatches {
 public:
  template <typename T>
  void exact(const char* field, T e, T g) {
    if (e != g) note(field, double(e), double(g), 0);
  }
  void near(const std::string& field, double e, double g, double tol) {
    if (!(std::abs(e - g) <= tol)) note(field, e, g, tol);
  }
  bool any() const { return count_ > 0; }
  std::string text() const { return out_.str(); }

 private:
  void note(const std::string& field, double e, double g, double tol) {
    if (count_++) out_ << "; ";
    out_ << field << ": expected " << e << ", got " << g << " (tolerance " << tol << ")";
  }
  std::ostringstream out_;
  int count_ = 0;
};

}  // namespace

bool matches(const HitRecord& expected, const HitRecord& got, const Tolerances& tol, std::string* why) {
  Mismatches m;
  m.exact("hit", int(expected.hit), int(got.hit));
  if (expected.hit && got.hit) {
    m.exact("instanceIndex", expected.instanceIndex, got.instanceIndex);
    m.exact("instanceCustomIndex", expected.instanceCustomIndex, got.instanceCustomIndex);
    m.exact("geometryIndex", expected.geometryIndex, got.geometryIndex);
    m.exact("primitiveIndex", expected.primitiveIndex, got.primitiveIndex);
    m.exact("hitKind", expected.hitKind, got.hitKind);
    m.exact("sbtRecordIndex", expected.sbtRecordIndex, got.sbtRecordIndex);
    m.near("t", expected.t, got.t, tol.t);
    for (uint32_t i = 0; i < expected.attributeCount && i < 4; ++i)
      m.near("attributes[" + std::to_string(i) + "]", expected.attributes[i], got.attributes[i], tol.attributes[i]);
    static const char* const axis[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      m.near(std::string("objectOrigin.") + axis[i], expected.objectOrigin[i], got.objectOrigin[i], tol.objectOrigin[i]);
      m.near(std::string("objectDirection.") + axis[i], expected.objectDirection[i], got.objectDirection[i],
             tol.objectDirection[i]);
    }
    for (int col = 0; col < 4; ++col) {
      for (int row = 0; row < 3; ++row) {
        const std::string at = "[" + std::to_string(col) + "][" + std::to_string(row) + "]";
        m.near("objectToWorld" + at, expected.objectToWorld[col][row], got.objectToWorld[col][row],
               tol.objectToWorld[col][row]);
        m.near("worldToObject" + at, expected.worldToObject[col][row], got.worldToObject[col][row],
               tol.worldToObject[col][row]);
      }
    }
  } else if (!expected.hit && !got.hit) {
    m.exact("missIndex", expected.missIndex, got.missIndex);
  }
  if (m.any() && why) *why = m.text();
  return !m.any();
}

bool matchesAny(const Scene& scene, const Ray& ray, const RayOutcome& outcome, const HitRecord& got,
                std::string* why) {
  std::string all;
  for (size_t i = 0; i < outcome.acceptable.size(); ++i) {
    const HitRecord& expected = outcome.acceptable[i];
    std::string reason;
    if (matches(expected, got, tolerancesFor(scene, ray, expected), &reason)) return true;
    all += (i ? " | outcome " : "outcome ") + std::to_string(i) + ": " + reason;
  }
  if (why) *why = all;
  return false;
}

}  // namespace ser
