#include "framework/ser/getters.h"

#include <algorithm>
#include <cmath>

#include "framework/capture/ray_builtins.h"
#include "framework/reference/outcome.h"

namespace ser {

namespace {

// Values the implementation only passes through (ray arguments) must come back bit-exact.
void exact3(Expectations& e, size_t i, const char* field, const glm::vec3& want, const glm::vec3& got) {
  for (int k = 0; k < 3; ++k) e.bitExact(i, std::string(field) + "[" + std::to_string(k) + "]", want[k], got[k]);
}

double maxNorm(const glm::dvec3& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }

// Error statistics use the field's magnitude scale (error_stats.h): the max norm of the vector or column.
void near3(Expectations& e, ErrorStats& s, size_t i, const char* field, const glm::dvec3& want, const glm::vec3& got,
           const glm::dvec3& tol) {
  for (int k = 0; k < 3; ++k) {
    e.near(i, std::string(field) + "[" + std::to_string(k) + "]", want[k], got[k], tol[k]);
    s.add(field, want[k], got[k], tol[k], maxNorm(want));
  }
}

void nearMatrix(Expectations& e, ErrorStats& s, size_t i, const char* field, const glm::dmat4x3& want,
                const glm::mat4x3& got, const glm::dmat4x3& tol) {
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 3; ++k) {
      e.near(i, std::string(field) + "[" + std::to_string(c) + "][" + std::to_string(k) + "]", want[c][k], got[c][k],
             tol[c][k]);
      s.add(field, want[c][k], got[c][k], tol[c][k], maxNorm(want[c]));
    }
}

uint32_t expectedRecord(const RayExpectation& x) {
  return x.kind == ObjectKind::Hit ? x.expected.sbtRecordIndex : x.expected.missIndex;
}

void stateBit(const CheckInput& in, Expectations& e, uint32_t bit, ObjectKind kind, const char* name) {
  e.equal(in.index, name, in.expect.kind == kind ? 1 : 0, (in.got.state & bit) ? 1 : 0);
}

// The execute payload goes in and comes out: the executed shader's words must be back in the caller's payload.
void checkPayload(const CheckInput& in, Expectations& e) {
  const bool ran = in.expect.kind == ObjectKind::Hit || in.expect.kind == ObjectKind::Miss;
  const uint32_t record = expectedRecord(in.expect);
  e.equalHex(in.index, "execute payload marker after the execute", ran ? (kPayloadMarker | record) : 0, in.got.payloadMarker);
  e.equalHex(in.index, "execute payload tail after the execute", ran ? (kPayloadTail | record) : 0, in.got.payloadTail);
}

// The flags the executed shader must see: the ray's, where the construction took them.
std::optional<uint32_t> flagsOf(const CheckInput& in) {
  return in.expect.flagsEncoded ? std::optional<uint32_t>(in.ray.flags) : std::nullopt;
}

// The executed shader runs for the ray the object holds: its ray built-ins too (ray_builtins.h).
void checkExecute(const CheckInput& in, Expectations& e, ErrorStats& s) {
  checkPayload(in, e);
  const CaptureRecord& x = in.executed;
  switch (in.expect.kind) {
    case ObjectKind::Empty:
      // Executing an empty hit object runs nothing.
      e.equal(in.index, "executed shader (0: none)", 0, x.shader);
      return;
    case ObjectKind::Miss:
      e.equal(in.index, "executed shader (2: miss)", kCaptureMiss, x.shader);
      if (x.shader != kCaptureMiss) return;
      e.equal(in.index, "executed miss record", in.expect.expected.missIndex, x.shaderRecord);
      checkRayBuiltins(e, in.index, in.ray, x, flagsOf(in), in.expect.tMax);
      return;
    case ObjectKind::Hit: {
      e.equal(in.index, "executed shader (1: closest-hit)", kCaptureHit, x.shader);
      if (x.shader != kCaptureHit) return;
      const HitRecord got = toHitRecord(x, !in.expect.expected.triangle);
      std::string why;
      e.check();
      if (!matches(in.expect.expected, got, in.expect.tol, &why)) e.mismatch(in.index, "executed closest-hit built-ins", why);
      checkRayBuiltins(e, in.index, in.ray, x, flagsOf(in), 0.0f);
      s.add("executed_t", in.expect.expected.t, got.t, in.expect.tol.t, std::fabs(in.expect.expected.t));
      return;
    }
    case ObjectKind::Unknown: return;
  }
}

std::vector<Getter> makeGetters() {
  return {
      {"is_hit", kAllKinds, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { stateBit(in, e, kStateHit, ObjectKind::Hit, "hitObjectIsHit"); }},
      {"is_miss", kAllKinds, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { stateBit(in, e, kStateMiss, ObjectKind::Miss, "hitObjectIsMiss"); }},
      {"is_empty", kAllKinds, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { stateBit(in, e, kStateEmpty, ObjectKind::Empty, "hitObjectIsEmpty"); }},
      {"ray_t_min", kHitKind | kMissKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { e.bitExact(in.index, "tMin", in.ray.tMin, in.got.tMin); }},
      {"ray_t_max", kHitKind | kMissKind, false, [](const CheckInput& in, Expectations& e, ErrorStats& s) {
         const auto& x = in.expect;
         if (x.kind == ObjectKind::Miss || x.exactTMax) {
           e.bitExact(in.index, "tMax", x.tMax, in.got.tMax);
         } else {  // a traced hit: tMax is the hit's t
           e.near(in.index, "tMax", x.expected.t, in.got.tMax, x.tol.t);
           s.add("t", x.expected.t, in.got.tMax, x.tol.t, std::fabs(x.expected.t));
         }
       }},
      {"ray_flags", kHitKind | kMissKind, true, [](const CheckInput& in, Expectations& e, ErrorStats&) { e.equalHex(in.index, "ray flags", in.ray.flags, in.got.rayFlags); }},
      {"world_ray_origin", kHitKind | kMissKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { exact3(e, in.index, "world origin", in.ray.origin, in.got.worldOrigin); }},
      {"world_ray_direction", kHitKind | kMissKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { exact3(e, in.index, "world direction", in.ray.direction, in.got.worldDirection); }},
      {"object_ray_origin", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats& s) { near3(e, s, in.index, "object_origin", in.expect.expected.objectOrigin, in.got.objectOrigin, in.expect.tol.objectOrigin); }},
      {"object_ray_direction", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats& s) { near3(e, s, in.index, "object_direction", in.expect.expected.objectDirection, in.got.objectDirection, in.expect.tol.objectDirection); }},
      {"object_to_world", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats& s) { nearMatrix(e, s, in.index, "object_to_world", in.expect.expected.objectToWorld, in.got.objectToWorld, in.expect.tol.objectToWorld); }},
      {"world_to_object", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats& s) { nearMatrix(e, s, in.index, "world_to_object", in.expect.expected.worldToObject, in.got.worldToObject, in.expect.tol.worldToObject); }},
      {"instance_custom_index", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { e.equalHex(in.index, "instance custom index", in.expect.expected.instanceCustomIndex, in.got.instanceCustomIndex); }},
      {"instance_id", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { e.equal(in.index, "instance id", in.expect.expected.instanceIndex, in.got.instanceId); }},
      {"geometry_index", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { e.equal(in.index, "geometry index", in.expect.expected.geometryIndex, in.got.geometryIndex); }},
      {"primitive_index", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { e.equal(in.index, "primitive index", in.expect.expected.primitiveIndex, in.got.primitiveIndex); }},
      {"hit_kind", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { e.equalHex(in.index, "hit kind", in.expect.expected.hitKind, in.got.hitKind); }},
      {"attributes", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats& s) {
         const HitRecord& x = in.expect.expected;
         for (uint32_t k = 0; k < x.attributeCount; ++k) {
           e.near(in.index, "attribute[" + std::to_string(k) + "]", x.attributes[k], in.got.attributes[k], in.expect.tol.attributes[k]);
           s.add(x.triangle ? "barycentrics" : "sphere_normal", x.attributes[k], in.got.attributes[k],
                 in.expect.tol.attributes[k], 1.0);
         }
       }},
      {"shader_binding_table_record_index", kHitKind | kMissKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { e.equal(in.index, "SBT record index", expectedRecord(in.expect), in.got.sbtRecordIndex); }},
      {"shader_record_buffer_handle", kHitKind | kMissKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { e.equal(in.index, "record id read through the handle", expectedRecord(in.expect), in.got.shaderRecordId); }},
      {"execute", kAllKinds, false, checkExecute},
  };
}

}  // namespace

const std::vector<Getter>& hitObjectGetters() {
  static const std::vector<Getter> getters = makeGetters();
  return getters;
}

const Getter& secondHitObjectCheck() {
  static const Getter check{"second_hit_object", kAllKinds, false, [](const CheckInput& in, Expectations& e, ErrorStats&) {
    e.equalHex(in.index, "second hit object state (IsHit | IsMiss << 1 | IsEmpty << 2)", kStateMiss, in.got.secondState);
    e.equal(in.index, "second hit object SBT record", in.ray.missIndex & 0xFFFF, in.got.secondSbtIndex);
  }};
  return check;
}

const Getter& bothPayloadsCheck() {
  static const Getter check{"both_payloads", kAllKinds, false, [](const CheckInput& in, Expectations& e, ErrorStats&) {
    const uint32_t i = static_cast<uint32_t>(in.index);
    static const char* what[] = {"trace payload marker after the reorder", "trace payload tail after the reorder",
                                 "execute payload marker after the reorder", "execute payload tail after the reorder"};
    for (uint32_t k = 0; k < 4; ++k) e.equalHex(in.index, what[k], livePayloadWord(i, k), in.got.livePayloads[k]);
  }};
  return check;
}

unsigned kindBit(ObjectKind k) {
  switch (k) {
    case ObjectKind::Hit: return kHitKind;
    case ObjectKind::Miss: return kMissKind;
    case ObjectKind::Empty: return kEmptyKind;
    case ObjectKind::Unknown: break;
  }
  return 0;
}

}  // namespace ser
