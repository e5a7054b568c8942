#include "framework/ser/getters.h"

#include <algorithm>
#include <cmath>

#include "framework/capture/ray_builtins.h"
#include "framework/compare/hit_fields_check.h"
#include "framework/reference/outcome.h"

namespace ser {

namespace {

// Values the implementation only passes through (ray arguments) must come back bit-exact.
void exact3(Expectations& e, size_t i, const char* field, const glm::vec3& want, const glm::vec3& got) {
  for (int k = 0; k < 3; ++k) e.bitExact(i, std::string(field) + "[" + std::to_string(k) + "]", want[k], got[k]);
}

// A float field of the hit (hit_fields.h): within its bound, its error on the field's scale.
template <typename T>
void nearField(const CheckInput& in, Expectations& e, ErrorStats& s, const FloatField<T>& f) {
  checkField(e, s, in.index, f, in.expect.expected, in.gotHit, in.expect.tol);
}

// An index of the hit (hit_fields.h): exact.
void exactField(const CheckInput& in, Expectations& e, const ExactField<uint32_t>& f) {
  e.equal(in.index, f.name, in.expect.expected.*f.member, in.gotHit.*f.member);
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
           nearField(in, e, s, kTField);
         }
       }},
      {"ray_flags", kHitKind | kMissKind, true, [](const CheckInput& in, Expectations& e, ErrorStats&) { e.equalHex(in.index, "ray flags", in.ray.flags, in.got.rayFlags); }},
      {"world_ray_origin", kHitKind | kMissKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { exact3(e, in.index, "world origin", in.ray.origin, in.got.worldOrigin); }},
      {"world_ray_direction", kHitKind | kMissKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { exact3(e, in.index, "world direction", in.ray.direction, in.got.worldDirection); }},
      {"object_ray_origin", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats& s) { nearField(in, e, s, kObjectOriginField); }},
      {"object_ray_direction", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats& s) { nearField(in, e, s, kObjectDirectionField); }},
      {"object_to_world", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats& s) { nearField(in, e, s, kObjectToWorldField); }},
      {"world_to_object", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats& s) { nearField(in, e, s, kWorldToObjectField); }},
      {"instance_custom_index", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { exactField(in, e, kInstanceCustomIndexField); }},
      {"instance_id", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { exactField(in, e, kInstanceIndexField); }},
      {"geometry_index", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { exactField(in, e, kGeometryIndexField); }},
      {"primitive_index", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { exactField(in, e, kPrimitiveIndexField); }},
      {"hit_kind", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats&) { exactField(in, e, kHitKindField); }},
      {"attributes", kHitKind, false, [](const CheckInput& in, Expectations& e, ErrorStats& s) { nearField(in, e, s, kAttributesField); }},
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

HitRecord toHitRecord(const HitObjectRecord& g, bool triangle) {
  HitRecord h;
  h.hit = (g.state & kStateHit) != 0;
  h.t = g.tMax;  // hitObjectGetRayTMax: a hit's t
  h.instanceIndex = g.instanceId;
  h.instanceCustomIndex = g.instanceCustomIndex;
  h.geometryIndex = g.geometryIndex;
  h.primitiveIndex = g.primitiveIndex;
  h.hitKind = g.hitKind;
  h.sbtRecordIndex = g.sbtRecordIndex;
  h.triangle = triangle;
  h.objectOrigin = glm::dvec3(g.objectOrigin);
  h.objectDirection = glm::dvec3(g.objectDirection);
  h.objectToWorld = glm::dmat4x3(g.objectToWorld);
  h.worldToObject = glm::dmat4x3(g.worldToObject);
  h.attributeCount = triangle ? 2 : 3;
  for (uint32_t k = 0; k < 4; ++k) h.attributes[k] = g.attributes[k];
  return h;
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
