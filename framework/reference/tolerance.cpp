#include "framework/reference/tolerance.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "framework/reference/hit_fields.h"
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
  const bool hits = expected.hit && got.hit, misses = !expected.hit && !got.hit;
  forEachHitField([&](const auto& f) {
    if constexpr (kIsFloatField<std::decay_t<decltype(f)>>) {
      if (!hits) return;
      for (size_t k = 0; k < componentsOf(f, expected); ++k)
        m.near(componentName(f.name, expected.*f.member, k), component(expected.*f.member, k),
               component(got.*f.member, k), component(tol.*f.tolerance, k));
    } else if (f.role == FieldRole::Kind || (f.role == FieldRole::Index && hits) ||
               (f.role == FieldRole::Miss && misses)) {
      m.exact(f.name, expected.*f.member, got.*f.member);
    }
  });
  if (m.any() && why) *why = m.text();
  return !m.any();
}

std::optional<size_t> firstMatch(const std::vector<HitRecord>& outcomes, const std::vector<Tolerances>& tolerances,
                                 const HitRecord& got, std::string* why) {
  std::string all;
  for (size_t i = 0; i < outcomes.size(); ++i) {
    std::string reason;
    if (matches(outcomes[i], got, tolerances.at(i), &reason)) return i;
    all += (i ? " | outcome " : "outcome ") + std::to_string(i) + ": " + reason;
  }
  if (why) *why = all;
  return std::nullopt;
}

bool matchesAny(const Scene& scene, const Ray& ray, const RayOutcome& outcome, const HitRecord& got,
                std::string* why) {
  std::vector<Tolerances> tolerances;
  for (const HitRecord& expected : outcome.acceptable) tolerances.push_back(tolerancesFor(scene, ray, expected));
  return firstMatch(outcome.acceptable, tolerances, got, why).has_value();
}

}  // namespace ser
