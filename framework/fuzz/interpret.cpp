#include "framework/fuzz/interpret.h"

#include <array>
#include <bit>
#include <string>

#include "framework/fuzz/scene.h"
#include "framework/reference/tolerance.h"
#include "shaders/fuzz.h"

namespace ser::fuzz {

namespace {

enum class Kind { Empty, Hit, Miss };

struct Object {
  Kind kind = Kind::Empty;
  Ray ray;          // the ray the object encodes
  HitRecord hit;    // a hit: the reference's
  Tolerances tol;
  uint32_t record = 0;    // the hit group or miss record it names
  bool traced = false;    // made by a trace
  bool indexSet = false;  // its record set by set-index
  bool fromQuery = false;  // recorded from a query, naming its record
};

using Words = std::array<uint32_t, kFuzzPayloadWords>;

float asFloat(uint32_t w) { return std::bit_cast<float>(w); }

struct Interpreter {
  const Program& p;
  Dialect d;
  bool raygen, queries;
  const std::vector<uint32_t>& out;
  Expectations& e;
  ErrorStats& stats;
  uint32_t lane = 0;
  std::vector<Object> objects;
  std::array<Words, 2> payloads{};
  uint32_t traceWord = 0;  // pt.x
  uint32_t iteration = 0;  // i0

  struct Space {
    uint32_t rayBase = 0, rayStride = 0, wordBase = 0, wordStride = 0;
  };
  uint32_t rayAt(const Space& sp, uint32_t rel) const { return sp.rayBase + rel + iteration * sp.rayStride; }
  uint32_t wordAt(const Space& sp, uint32_t rel) const { return sp.wordBase + rel + iteration * sp.wordStride; }
  uint32_t got(uint32_t w) const { return out[size_t(lane) * p.wordsPerLane + w]; }
  const Ray& rayOf(uint32_t slot) const { return p.rays[size_t(lane) * p.raysPerLane + slot]; }
  const FuzzHitInput& hitOf(uint32_t slot) const { return p.hits[size_t(lane) * p.raysPerLane + slot]; }
  static std::string field(uint32_t w, const std::string& what) { return "word " + std::to_string(w) + " (" + what + ")"; }

  bool ext() const { return d == Dialect::Ext; }

  void trace(Object& o, const Ray& ray) {
    o = Object{};
    o.ray = ray;
    o.traced = true;
    const HitRecord h = referenceOutcome(ray);
    if (h.hit) {
      o.kind = Kind::Hit;
      o.hit = h;
      o.tol = tolerancesFor(fuzzScene(), ray, h);
      o.record = h.sbtRecordIndex;
    } else {
      o.kind = Kind::Miss;
      o.record = ray.missIndex & 0xFFFF;
    }
  }

  void exact3(uint32_t w, const std::string& what, const glm::vec3& want) {
    for (uint32_t k = 0; k < 3; ++k) e.bitExact(lane, field(w + k, what + "[" + std::to_string(k) + "]"), want[k], asFloat(got(w + k)));
  }
  void near(uint32_t w, const std::string& what, double want, double tol) {
    e.near(lane, field(w, what), want, asFloat(got(w)), tol);
    stats.add(what, want, asFloat(got(w)), tol, std::max(1.0, std::abs(want)));
  }

  void getter(const Stmt& s, uint32_t w) {
    const Object& o = objects[s.object];
    const std::string name = std::string(getterName(s.getter)) + " of h" + std::to_string(s.object);
    switch (s.getter) {
      case Getter::IsHit:
      case Getter::IsMiss:
      case Getter::IsEmpty: {
        const auto u = e.under(src("spv.state"));
        const Kind k = s.getter == Getter::IsHit ? Kind::Hit : s.getter == Getter::IsMiss ? Kind::Miss : Kind::Empty;
        e.equal(lane, field(w, name), o.kind == k ? 1 : 0, got(w));
        return;
      }
      case Getter::RecordHandle: {
        if (o.kind == Kind::Empty) {
          const auto u = e.under(src("spv.state"));  // the program reads no handle of an empty object
          e.equalHex(lane, field(w, name + ": the empty object's marker"), kFuzzNoRecord, got(w));
        } else {
          const auto u = e.under(src("spv.get.record_handle"));
          e.equal(lane, field(w, name + ": the record id read through it"), o.record, got(w));
        }
        return;
      }
      default: break;
    }
    if (o.kind == Kind::Empty) return;  // nothing else is defined for an empty object
    const auto ray = e.under(src("spv.get.ray"));
    switch (s.getter) {
      case Getter::RayTMin: e.bitExact(lane, field(w, name), o.ray.tMin, asFloat(got(w))); return;
      case Getter::RayTMax:
        if (o.kind == Kind::Miss) e.bitExact(lane, field(w, name), o.ray.tMax, asFloat(got(w)));
        else near(w, name + " (the hit's t)", o.hit.t, o.tol.t);
        return;
      case Getter::RayFlags:
        if (ext()) e.equalHex(lane, field(w, name), o.ray.flags, got(w));
        return;
      case Getter::WorldOrigin: exact3(w, name, o.ray.origin); return;
      case Getter::WorldDirection: exact3(w, name, o.ray.direction); return;
      case Getter::SbtIndex: {
        const auto u = e.under(o.fromQuery ? src("spv.from_query") : o.indexSet ? src("spv.set_sbt_index") : src("spv.get.sbt_index"));
        e.equal(lane, field(w, name), o.record, got(w));
        return;
      }
      default: break;
    }
    if (o.kind != Kind::Hit) return;  // the rest is defined for hits only
    const auto space = e.under(src("spv.get.object_space"));
    switch (s.getter) {
      case Getter::ObjectOrigin:
        for (uint32_t k = 0; k < 3; ++k) near(w + k, name + "[" + std::to_string(k) + "]", o.hit.objectOrigin[k], o.tol.objectOrigin[k]);
        return;
      case Getter::ObjectDirection:
        for (uint32_t k = 0; k < 3; ++k) near(w + k, name + "[" + std::to_string(k) + "]", o.hit.objectDirection[k], o.tol.objectDirection[k]);
        return;
      case Getter::ObjectToWorld:
      case Getter::WorldToObject: {
        const bool o2w = s.getter == Getter::ObjectToWorld;
        for (uint32_t c = 0; c < 4; ++c)
          for (uint32_t r = 0; r < 3; ++r)
            near(w + c * 3 + r, name + "[" + std::to_string(c) + "][" + std::to_string(r) + "]",
                 (o2w ? o.hit.objectToWorld : o.hit.worldToObject)[c][r], (o2w ? o.tol.objectToWorld : o.tol.worldToObject)[c][r]);
        return;
      }
      default: break;
    }
    const auto indices = e.under(src("spv.get.indices"));
    switch (s.getter) {
      case Getter::CustomIndex: e.equal(lane, field(w, name), o.hit.instanceCustomIndex, got(w)); return;
      case Getter::InstanceId: e.equal(lane, field(w, name), o.hit.instanceIndex, got(w)); return;
      case Getter::GeometryIndex: e.equal(lane, field(w, name), o.hit.geometryIndex, got(w)); return;
      case Getter::PrimitiveIndex: e.equal(lane, field(w, name), o.hit.primitiveIndex, got(w)); return;
      case Getter::HitKind: e.equalHex(lane, field(w, name), o.hit.hitKind, got(w)); return;
      case Getter::Attributes: {
        const auto u = e.under(src("spv.get.attributes"));
        for (uint32_t k = 0; k < o.hit.attributeCount; ++k)
          near(w + k, name + "[" + std::to_string(k) + "]", o.hit.attributes[k], o.tol.attributes[k]);
        if (o.hit.attributeCount == 2) e.bitExact(lane, field(w + 2, name + "[2]: the program's 0"), 0.0f, asFloat(got(w + 2)));
        return;
      }
      default: return;
    }
  }

  // hitObjectExecuteShader (fused: EXT's hitObjectTraceReorderExecuteEXT, a pipeline trace ray instruction) of o
  // with payload `pl`, whose words the program wrote at w.
  void execute(const Object& o, uint32_t pl, uint32_t w, bool fused, const std::string& what) {
    Words& pw = payloads[pl];
    const Words before = pw;
    Words now;
    for (uint32_t k = 0; k < kFuzzPayloadWords; ++k) now[k] = got(w + k);
    const auto unchanged = [&](const char* why) {
      for (uint32_t k = 0; k < kFuzzPayloadWords; ++k)
        e.equalHex(lane, field(w + k, what + ": payload word " + std::to_string(k) + ", " + why), before[k], now[k]);
    };
    // The executed shader's view of the object: the equivalence sentence for a traced EXT object, else D3D12.
    const Source& view = ext() && o.traced && !o.indexSet ? src("spv.execute.equivalence") : src("d3d12.execute.system_values");
    switch (o.kind) {
      case Kind::Empty: {
        const auto u = e.under(src("spv.execute.empty"));
        unchanged("nothing runs for an empty object");
        break;
      }
      case Kind::Miss: {
        {
          const auto u = e.under(src("spv.execute"));
          e.equalHex(lane, field(w, what + ": the miss shader of record " + std::to_string(o.record) + " ran once"),
                     fuzzChain(before[0], kFuzzTagMiss | o.record), now[0]);
          for (uint32_t k : {1u, 2u, 3u, 4u, 5u, 15u, 16u, 17u, 18u, 19u, 20u})
            e.equalHex(lane, field(w + k, what + ": the miss shader's word"), kFuzzNoValue | k, now[k]);
        }
        const auto u = e.under(view);
        e.bitExact(lane, field(w + 6, what + ": gl_RayTmaxEXT in the miss shader"), o.ray.tMax, asFloat(now[6]));
        e.bitExact(lane, field(w + 7, what + ": gl_RayTminEXT in the miss shader"), o.ray.tMin, asFloat(now[7]));
        exact3(w + 8, what + ": gl_WorldRayOriginEXT in the miss shader", o.ray.origin);
        exact3(w + 11, what + ": gl_WorldRayDirectionEXT in the miss shader", o.ray.direction);
        flags(o, w, now, what);
        break;
      }
      case Kind::Hit: {
        const uint32_t tag = (o.hit.triangle ? kFuzzTagTriangle : kFuzzTagSphere) | o.record;
        if ((o.ray.flags & kRaySkipClosestHitShader) && fused) {
          const auto u = e.under(src("vk.traversal.skip_closest_hit"));
          unchanged("no closest-hit runs for a SkipClosestHitShader hit");
          break;
        }
        if (o.ray.flags & kRaySkipClosestHitShader) {
          // Traced with SkipClosestHitShader and executed apart from the trace: the texts leave open whether the
          // closest-hit runs; either passes, anything else fails.
          const bool ran = now[0] == fuzzChain(before[0], tag);
          {
            const auto u = e.under(src("open.trace_skip_closest_hit.execute"));
            e.equal(lane, field(w, what + ": the closest-hit of a SkipClosestHitShader hit ran (1) or nothing ran (0)"), 1, ran ? 1 : 0);
          }
          if (!ran) {
            const auto u = e.under(src("spv.execute"));
            unchanged("nothing ran (the other outcome left open)");
            break;
          }
        }
        {
          const auto u = e.under(src("spv.execute"));
          e.equalHex(lane, field(w, what + ": the closest-hit of record " + std::to_string(o.record) + " ran once"),
                     fuzzChain(before[0], tag), now[0]);
        }
        {
          const auto u = e.under(view);
          const std::string in = what + ": in the executed closest-hit, ";
          e.equal(lane, field(w + 1, in + "gl_PrimitiveID"), o.hit.primitiveIndex, now[1]);
          e.equal(lane, field(w + 2, in + "gl_InstanceID"), o.hit.instanceIndex, now[2]);
          e.equal(lane, field(w + 3, in + "gl_InstanceCustomIndexEXT"), o.hit.instanceCustomIndex, now[3]);
          e.equal(lane, field(w + 4, in + "gl_GeometryIndexEXT"), o.hit.geometryIndex, now[4]);
          e.equalHex(lane, field(w + 5, in + "gl_HitKindEXT"), o.hit.hitKind, now[5]);
          near(w + 6, in + "gl_RayTmaxEXT (the hit's t)", o.hit.t, o.tol.t);
          e.bitExact(lane, field(w + 7, in + "gl_RayTminEXT"), o.ray.tMin, asFloat(now[7]));
          exact3(w + 8, in + "gl_WorldRayOriginEXT", o.ray.origin);
          exact3(w + 11, in + "gl_WorldRayDirectionEXT", o.ray.direction);
          for (uint32_t k = 0; k < 3; ++k)
            near(w + 18 + k, in + "gl_ObjectRayOriginEXT[" + std::to_string(k) + "]", o.hit.objectOrigin[k], o.tol.objectOrigin[k]);
        }
        {
          const auto u = e.under(ext() ? src("glsl.execute.attributes") : src("d3d12.execute.system_values"));
          for (uint32_t k = 0; k < o.hit.attributeCount; ++k)
            near(w + 15 + k, what + ": the executed closest-hit's attribute " + std::to_string(k), o.hit.attributes[k], o.tol.attributes[k]);
        }
        if (o.hit.attributeCount == 2) {
          const auto u = e.under(src("spv.execute"));
          e.bitExact(lane, field(w + 17, what + ": the triangle closest-hit's 0"), 0.0f, asFloat(now[17]));
        }
        flags(o, w, now, what);
        break;
      }
    }
    pw = now;  // checked: later statements start from what the implementation left
  }

  // gl_IncomingRayFlagsEXT in an executed shader: the object's flags by D3D12 alone (an execute is no trace call);
  // an NV object holds no flags.
  void flags(const Object& o, uint32_t w, const Words& now, const std::string& what) {
    if (!ext()) return;
    const auto u = e.under(src("d3d12.execute.incoming_flags"));
    e.equalHex(lane, field(w + 14, what + ": gl_IncomingRayFlagsEXT in the executed shader (the object's flags)"), o.ray.flags, now[14]);
  }

  bool cond(const Stmt& s) const {
    switch (s.cond) {
      case Cond::Control: return p.control[s.condA] != 0;
      case Cond::LaneMod: return lane % s.condA == s.condB;
      case Cond::IsHit: return objects[s.condA].kind == Kind::Hit;
      case Cond::IsMiss: return objects[s.condA].kind == Kind::Miss;
      case Cond::NotEmpty: return objects[s.condA].kind != Kind::Empty;
      case Cond::LoopParity: return ((iteration + lane) & 1) == s.condA;
    }
    return false;
  }

  void block(const Space& sp, const std::vector<Stmt>& body) {
    for (const Stmt& s : body) statement(sp, s);
  }

  void statement(const Space& sp, const Stmt& s) {
    Object& o = objects[s.object];
    const std::string what = "h" + std::to_string(s.object);
    switch (s.op) {
      case Op::RecordEmpty: o = Object{}; break;
      case Op::Trace: {
        trace(o, rayOf(rayAt(sp, s.ray)));
        const uint32_t w = wordAt(sp, s.word);
        const auto u = e.under(src("spv.trace.populates"));  // no closest-hit or miss shader runs
        e.equalHex(lane, field(w, "the trace payload's word 0 after tracing " + what), s.payload == 2 ? traceWord : payloads[s.payload][0], got(w));
        break;
      }
      case Op::RecordMiss: {
        const Ray& r = rayOf(rayAt(sp, s.ray));
        o = Object{};
        o.kind = Kind::Miss;
        o.ray = r;
        if (!ext()) o.ray.flags = 0;  // NV record-miss takes no flags
        o.record = r.missIndex & 0xFFFF;
        break;
      }
      case Op::RecordHit: {
        const uint32_t slot = rayAt(sp, s.ray);
        if (ext()) {  // the trace of that ray, then set-index (EXT has no record-hit)
          trace(o, rayOf(slot));
          if (s.value) {
            o.record ^= s.value;
            o.indexSet = true;
          }
          break;
        }
        const FuzzHitInput& in = hitOf(slot);
        if (!in.valid) {
          o = Object{};
          break;
        }
        // The hit the trace of that ray makes, recorded with its values: t-max the given t, exactly; the record
        // offset and stride or the index given; no flags (NV record-hit takes none).
        trace(o, rayOf(slot));
        o.traced = false;
        o.ray.flags = 0;
        o.ray.tMax = in.t;
        o.hit.t = in.t;
        o.tol.t = 0;
        for (uint32_t k = 0; k < o.hit.attributeCount; ++k) {
          o.hit.attributes[k] = in.attributes[k];
          o.tol.attributes[k] = 0;
        }
        o.record = in.sbtRecordIndex;
        o.indexSet = s.value != 0;
        break;
      }
      case Op::RecordFromQuery: {
        const uint32_t slot = rayAt(sp, s.ray);
        const FuzzHitInput& in = hitOf(slot);
        if (!in.valid) {  // no hit to record: the lane records an empty object
          o = Object{};
          break;
        }
        trace(o, rayOf(slot));  // NV (or no queries): that trace; EXT: the hit the query commits (its ray skips AABBs)
        if (ext() && queries) {
          o.traced = false;
          o.fromQuery = true;
          o.record = in.sbtRecordIndex;
        }
        break;
      }
      case Op::SetIndex:
        if (ext() && o.kind != Kind::Empty) {
          o.record ^= s.value;
          o.indexSet = true;
        }
        break;
      case Op::Get: getter(s, wordAt(sp, s.word)); break;
      case Op::Reorder: break;  // invisible to every invocation's state (spv.reorder.invisible)
      case Op::Execute:
      case Op::ReorderExecute: execute(o, s.payload, wordAt(sp, s.word), false, "executing " + what); break;
      case Op::TraceReorderExecute:
        trace(o, rayOf(rayAt(sp, s.ray)));
        execute(o, s.payload, wordAt(sp, s.word), ext() && raygen,
                (ext() && raygen ? "trace-reorder-execute of " : raygen ? "trace, reorder, execute of " : "trace, execute of ") + what);
        break;
      case Op::SetPayload:
        if (s.payload == 2) traceWord = s.value;
        else payloads[s.payload][0] = s.value;
        break;
      case Op::If: block(sp, cond(s) ? s.body : s.orElse); break;
      case Op::Loop: {
        const Space inner{sp.rayBase + s.ray, s.bodyRays, sp.wordBase + s.word, s.bodyWords};
        const uint32_t n = s.divergentCount ? 1 + lane % s.count : s.count;
        for (iteration = 0; iteration < n; ++iteration) block(inner, s.body);
        iteration = 0;
        break;
      }
    }
  }
};

}  // namespace

void checkProgram(const Program& p, Dialect d, const std::vector<uint32_t>& out, Expectations& e, ErrorStats& stats,
                  bool raygen, bool queries) {
  for (uint32_t lane = 0; lane < kFuzzLanes; ++lane) {
    Interpreter in{p, d, raygen, queries, out, e, stats};
    in.lane = lane;
    in.objects.assign(p.objects, Object{});
    for (uint32_t j = 0; j < 2; ++j)
      for (uint32_t k = 0; k < kFuzzPayloadWords; ++k) in.payloads[j][k] = p.payloadInit[j][k];
    in.traceWord = p.traceInit[0];
    in.block({}, p.body);
  }
}

}  // namespace ser::fuzz
