// The fields of a HitRecord, each defined once: its name (snake_case: the expected/ files' key, mismatch
// messages, error statistics), its member, and for a float field its bound in Tolerances and the magnitude
// its error is measured against (framework/compare/error_stats.h). Matching (tolerance.cpp), the expected/
// files (expected_file.cpp), the scene cases' error statistics and the hit-object getters go through them.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "framework/reference/hit_record.h"
#include "framework/reference/tolerance.h"

namespace ser {

// What an exact field says about the record.
enum class FieldRole {
  Kind,   // hit or miss
  Miss,   // compared between two misses
  Index,  // compared between two hits
  Shape,  // how the record is laid out (which attributes, how many): never compared
};

// How a float component's error is scaled: by |t|; by 1 (barycentrics and unit normals lie in [0, 1]); by
// the max norm of its vector; by the largest entry of its matrix's 3x3 part (columns 0-2) or of its
// translation (column 3).
enum class ErrorScale { Magnitude, Unit, VectorNorm, MatrixPart };

template <typename T>
struct ExactField {
  const char* name;
  T HitRecord::*member;
  FieldRole role;
};

template <typename T>
struct FloatField {
  const char* name;
  T HitRecord::*member;
  T Tolerances::*tolerance;
  ErrorScale scale;
};

inline constexpr ExactField<bool> kHitField{"hit", &HitRecord::hit, FieldRole::Kind};
inline constexpr ExactField<uint32_t> kMissIndexField{"miss_index", &HitRecord::missIndex, FieldRole::Miss};
inline constexpr FloatField<double> kTField{"t", &HitRecord::t, &Tolerances::t, ErrorScale::Magnitude};
inline constexpr ExactField<uint32_t> kInstanceIndexField{"instance_index", &HitRecord::instanceIndex,
                                                          FieldRole::Index};
inline constexpr ExactField<uint32_t> kInstanceCustomIndexField{"instance_custom_index",
                                                                &HitRecord::instanceCustomIndex, FieldRole::Index};
inline constexpr ExactField<uint32_t> kGeometryIndexField{"geometry_index", &HitRecord::geometryIndex,
                                                          FieldRole::Index};
inline constexpr ExactField<uint32_t> kPrimitiveIndexField{"primitive_index", &HitRecord::primitiveIndex,
                                                           FieldRole::Index};
inline constexpr ExactField<uint32_t> kHitKindField{"hit_kind", &HitRecord::hitKind, FieldRole::Index};
inline constexpr ExactField<uint32_t> kSbtRecordIndexField{"sbt_record_index", &HitRecord::sbtRecordIndex,
                                                           FieldRole::Index};
inline constexpr ExactField<bool> kTriangleField{"triangle", &HitRecord::triangle, FieldRole::Shape};
inline constexpr FloatField<glm::dvec3> kObjectOriginField{"object_origin", &HitRecord::objectOrigin,
                                                           &Tolerances::objectOrigin, ErrorScale::VectorNorm};
inline constexpr FloatField<glm::dvec3> kObjectDirectionField{"object_direction", &HitRecord::objectDirection,
                                                              &Tolerances::objectDirection, ErrorScale::VectorNorm};
inline constexpr FloatField<glm::dmat4x3> kObjectToWorldField{"object_to_world", &HitRecord::objectToWorld,
                                                              &Tolerances::objectToWorld, ErrorScale::MatrixPart};
inline constexpr FloatField<glm::dmat4x3> kWorldToObjectField{"world_to_object", &HitRecord::worldToObject,
                                                              &Tolerances::worldToObject, ErrorScale::MatrixPart};
inline constexpr FloatField<std::array<double, 4>> kAttributesField{"attributes", &HitRecord::attributes,
                                                                    &Tolerances::attributes, ErrorScale::Unit};
inline constexpr ExactField<uint32_t> kAttributeCountField{"attribute_count", &HitRecord::attributeCount,
                                                           FieldRole::Shape};

// Every field, in the expected/ files' order.
template <typename F>
void forEachHitField(F&& f) {
  f(kHitField), f(kMissIndexField), f(kTField), f(kInstanceIndexField), f(kInstanceCustomIndexField);
  f(kGeometryIndexField), f(kPrimitiveIndexField), f(kHitKindField), f(kSbtRecordIndexField), f(kTriangleField);
  f(kObjectOriginField), f(kObjectDirectionField), f(kObjectToWorldField), f(kWorldToObjectField);
  f(kAttributesField), f(kAttributeCountField);
}

template <typename T>
inline constexpr bool kIsFloatField = false;
template <typename T>
inline constexpr bool kIsFloatField<FloatField<T>> = true;

// The float fields only, in the same order (the Tolerances a record carries).
template <typename F>
void forEachFloatField(F&& f) {
  forEachHitField([&](const auto& field) {
    if constexpr (kIsFloatField<std::decay_t<decltype(field)>>) f(field);
  });
}

// ---- the components of a float field's value ----

inline size_t componentCount(const double&) { return 1; }
inline size_t componentCount(const glm::dvec3&) { return 3; }
inline size_t componentCount(const glm::dmat4x3&) { return 12; }
inline size_t componentCount(const std::array<double, 4>&) { return 4; }

inline double component(const double& v, size_t) { return v; }
inline double component(const glm::dvec3& v, size_t k) { return v[static_cast<int>(k)]; }
inline double component(const glm::dmat4x3& m, size_t k) { return m[static_cast<int>(k / 3)][static_cast<int>(k % 3)]; }
inline double component(const std::array<double, 4>& a, size_t k) { return a[k]; }

// "t", "object_origin[2]", "object_to_world[3][0]" (column, row), "attributes[1]".
inline std::string componentName(const char* field, const double&, size_t) { return field; }
inline std::string componentName(const char* field, const glm::dvec3&, size_t k) {
  return std::string(field) + "[" + std::to_string(k) + "]";
}
inline std::string componentName(const char* field, const std::array<double, 4>&, size_t k) {
  return std::string(field) + "[" + std::to_string(k) + "]";
}
inline std::string componentName(const char* field, const glm::dmat4x3&, size_t k) {
  return std::string(field) + "[" + std::to_string(k / 3) + "][" + std::to_string(k % 3) + "]";
}

// The components `record`'s value of the field has: the attributes up to attributeCount, all of the others.
template <typename T>
size_t componentsOf(const FloatField<T>& f, const HitRecord& record) {
  if constexpr (std::is_same_v<T, std::array<double, 4>>)
    if (f.member == &HitRecord::attributes) return record.attributeCount < 4 ? record.attributeCount : 4;
  return componentCount(record.*f.member);
}

// The magnitude component k's error is measured against, for the expected value `e`.
template <typename T>
double errorScale(const FloatField<T>& f, const T& e, size_t k) {
  const auto maxAbs = [](const glm::dvec3& v) {
    return std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
  };
  switch (f.scale) {
    case ErrorScale::Magnitude: return std::fabs(component(e, k));
    case ErrorScale::Unit: return 1.0;
    case ErrorScale::VectorNorm:
      if constexpr (std::is_same_v<T, glm::dvec3>) return maxAbs(e);
      break;
    case ErrorScale::MatrixPart:
      if constexpr (std::is_same_v<T, glm::dmat4x3>) {
        if (k / 3 == 3) return maxAbs(e[3]);
        return std::fmax(maxAbs(e[0]), std::fmax(maxAbs(e[1]), maxAbs(e[2])));
      }
      break;
  }
  return std::fabs(component(e, k));
}

// The error statistics' name of the field for record `e`: the attributes are barycentrics of a triangle or
// the sphere program's normal.
template <typename T>
const char* statisticsName(const FloatField<T>& f, const HitRecord& e) {
  if constexpr (std::is_same_v<T, std::array<double, 4>>)
    if (f.member == &HitRecord::attributes) return e.triangle ? "barycentrics" : "sphere_normal";
  return f.name;
}

}  // namespace ser
