#include "framework/fuzz/program.h"

#include <cstdio>
#include <functional>
#include <map>

#include "framework/fuzz/scene.h"
#include "shaders/fuzz.h"

namespace ser::fuzz {

uint64_t Rng::next() {
  uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

const char* getterName(Getter g) {
  static const char* names[kGetterCount] = {
      "is_hit", "is_miss", "is_empty", "ray_t_min", "ray_t_max", "ray_flags", "world_ray_origin",
      "world_ray_direction", "object_ray_origin", "object_ray_direction", "object_to_world", "world_to_object",
      "instance_custom_index", "instance_id", "geometry_index", "primitive_index", "hit_kind", "attributes",
      "shader_binding_table_record_index", "shader_record_buffer_handle"};
  return names[static_cast<uint32_t>(g)];
}

uint32_t getterWords(Getter g) {
  switch (g) {
    case Getter::WorldOrigin:
    case Getter::WorldDirection:
    case Getter::ObjectOrigin:
    case Getter::ObjectDirection:
    case Getter::Attributes: return 3;
    case Getter::ObjectToWorld:
    case Getter::WorldToObject: return 12;
    default: return 1;
  }
}

namespace {

// Draws a program's statements; ray slots and output words are counted per iteration space (the loop body's
// or the top level's).
struct Generator {
  Rng& rng;
  uint32_t objects;
  bool skips;
  // Static trace and execute sites left: lavapipe compiles the traversal and every hit shader into each site of
  // the lowered pipeline (about a second a site on 2 cores), so a program's cost is its sites, not its statements.
  uint32_t sites;

  static uint32_t sitesOf(Op op) {
    return op == Op::Trace || op == Op::Execute || op == Op::ReorderExecute || op == Op::RecordHit ||
                   op == Op::RecordFromQuery
               ? 1
           : op == Op::TraceReorderExecute                                                      ? 2
                                                                                                : 0;
  }

  uint32_t hintBits() {
    static constexpr uint32_t common[] = {0, 1, 16, 32};
    return rng.percent(40) ? common[rng.below(4)] : rng.below(33);
  }
  void hint(Stmt& s) {
    s.hint = static_cast<HintExpr>(rng.below(4));
    s.hintValue = static_cast<uint32_t>(rng.next());
    s.bits = hintBits();
  }
  void traceArgs(Stmt& s, uint32_t& rays) {
    s.literal = 0;
    for (uint32_t bit : {kLitFlags, kLitCull, kLitOffset, kLitStride, kLitMiss})
      if (rng.percent(35)) s.literal |= bit;
    s.args = drawArguments(rng, skips);
    s.ray = rays++;
  }

  std::vector<Stmt> block(uint32_t n, int depth, bool inLoop, uint32_t& rays, uint32_t& words) {
    std::vector<Stmt> out;
    for (uint32_t k = 0; k < n; ++k) out.push_back(statement(depth, inLoop, rays, words));
    return out;
  }

  Stmt statement(int depth, bool inLoop, uint32_t& rays, uint32_t& words) {
    // Weights: traces, getters and executes most; control flow only above the deepest level.
    static constexpr std::pair<Op, uint32_t> weights[] = {
        {Op::RecordEmpty, 4}, {Op::Trace, 18}, {Op::RecordMiss, 7}, {Op::SetIndex, 6}, {Op::Get, 26},
        {Op::Reorder, 8}, {Op::Execute, 13}, {Op::ReorderExecute, 5}, {Op::TraceReorderExecute, 6},
        {Op::SetPayload, 3}, {Op::If, 7}, {Op::Loop, 4}, {Op::RecordHit, 6}, {Op::RecordFromQuery, 5}};
    uint32_t total = 0;
    for (const auto& w : weights) total += w.second;
    Op op = Op::Get;
    for (uint32_t r = rng.below(total); const auto& w : weights) {
      if (r < w.second) { op = w.first; break; }
      r -= w.second;
    }
    if ((op == Op::If || op == Op::Loop) && depth >= 2) op = Op::Get;
    if (op == Op::Loop && inLoop) op = Op::If;
    if (op == Op::RecordFromQuery && !skips) op = Op::RecordHit;
    if (sitesOf(op) > sites) op = Op::Get;
    sites -= sitesOf(op);
    Stmt s;
    s.op = op;
    s.object = rng.below(objects);
    switch (op) {
      case Op::RecordEmpty: break;
      case Op::Trace:
        s.payload = rng.below(3);
        traceArgs(s, rays);
        s.word = words++;  // the trace payload's word 0 after the trace
        break;
      case Op::RecordMiss:
        traceArgs(s, rays);
        s.literal &= kLitFlags | kLitMiss;
        s.args.missIndex &= 0xFFFF;  // see generate()
        break;
      case Op::SetIndex: s.value = 1 + rng.below(3); break;
      case Op::RecordHit:
      case Op::RecordFromQuery:
        traceArgs(s, rays);
        s.literal = 0;  // record-hit is given the lane's values (EXT traces the same ray)
        s.value = rng.percent(50) ? 0 : 1 + rng.below(3);  // with an index: another record of the hit's kind
        if (op == Op::RecordFromQuery) {  // every lane's ray skips AABBs: the query's candidates are triangles only
          s.args.flags = (s.args.flags & ~kRaySkipTriangles) | kRaySkipAabbs;
          s.literal = kLitFlags;
        }
        break;
      case Op::Get:
        s.getter = static_cast<Getter>(rng.below(kGetterCount));
        s.word = words;
        words += getterWords(s.getter);
        break;
      case Op::Reorder:
        s.reorder = static_cast<ReorderForm>(rng.below(3));
        hint(s);
        break;
      case Op::Execute:
      case Op::ReorderExecute:
      case Op::TraceReorderExecute:
        s.payload = rng.below(2);
        if (op != Op::Execute) {
          s.reorder = rng.percent(50) ? ReorderForm::Hinted : ReorderForm::None;
          hint(s);
        }
        if (op == Op::TraceReorderExecute) traceArgs(s, rays);
        s.word = words;
        words += kFuzzPayloadWords;
        break;
      case Op::SetPayload:
        s.payload = rng.below(3);
        s.value = static_cast<uint32_t>(rng.next());
        break;
      case Op::If: {
        static constexpr Cond outside[] = {Cond::Control, Cond::LaneMod, Cond::IsHit, Cond::IsMiss, Cond::NotEmpty};
        s.cond = inLoop && rng.percent(25) ? Cond::LoopParity : outside[rng.below(5)];
        s.condA = s.cond == Cond::Control ? rng.below(4) : s.cond == Cond::LaneMod ? 2 + rng.below(3)
                  : s.cond == Cond::LoopParity ? rng.below(2) : rng.below(objects);
        s.condB = s.cond == Cond::LaneMod ? rng.below(s.condA) : 0;
        s.body = block(1 + rng.below(3), depth + 1, inLoop, rays, words);
        if (rng.percent(50)) s.orElse = block(1 + rng.below(2), depth + 1, inLoop, rays, words);
        break;
      }
      case Op::Loop: {
        s.count = 2 + rng.below(2);
        s.divergentCount = rng.percent(50);
        s.body = block(1 + rng.below(4), depth + 1, true, s.bodyRays, s.bodyWords);
        s.ray = rays;
        s.word = words;
        rays += s.count * s.bodyRays;
        words += s.count * s.bodyWords;
        break;
      }
    }
    return s;
  }
};


Rng programRng(uint64_t seed) { return Rng(seed * 0x2545F4914F6CDD1Dull + 0x1234567); }

}  // namespace

void forEachRay(const std::vector<Stmt>& body, uint32_t base, uint32_t stride, uint32_t iterations,
                const std::function<void(const Stmt&, uint32_t)>& f) {
  for (const Stmt& s : body) {
    if (usesRay(s.op))
      for (uint32_t i = 0; i < iterations; ++i) f(s, base + s.ray + i * stride);
    if (s.op == Op::If) {
      forEachRay(s.body, base, stride, iterations, f);
      forEachRay(s.orElse, base, stride, iterations, f);
    }
    if (s.op == Op::Loop) forEachRay(s.body, base + s.ray, s.bodyRays, s.count, f);
  }
}

bool skipsPrimitives(uint64_t seed) { return programRng(seed).percent(35); }

Program generate(uint64_t seed) {
  Program p;
  p.seed = seed;
  Rng rng = programRng(seed);
  p.skipsPrimitives = rng.percent(35);
  p.objects = 2 + rng.below(2);
  Generator g{rng, p.objects, p.skipsPrimitives, 2 + rng.below(5)};
  // A prelude makes most objects something (a trace, or a recorded miss) before the statements use them.
  for (uint32_t k = 0; k < p.objects; ++k) {
    if (!rng.percent(70)) continue;
    Stmt s;
    s.op = g.sites && rng.percent(70) ? Op::Trace : Op::RecordMiss;
    s.object = k;
    g.sites -= Generator::sitesOf(s.op);
    s.payload = rng.below(3);
    g.traceArgs(s, p.raysPerLane);
    if (s.op == Op::Trace) s.word = p.wordsPerLane++;
    else {
      s.literal &= kLitFlags | kLitMiss;
      s.args.missIndex &= 0xFFFF;
    }
    p.body.push_back(s);
  }
  for (Stmt& s : g.block(8 + rng.below(13), 0, false, p.raysPerLane, p.wordsPerLane)) p.body.push_back(std::move(s));
  p.wordsPerLane = std::max(p.wordsPerLane, 1u);
  for (int k = 0; k < 4; ++k) p.control.push_back(rng.percent(50) ? 0u : 1 + rng.below(0xFFFF));
  for (auto& init : p.payloadInit) {
    const uint32_t a = static_cast<uint32_t>(rng.next());
    for (uint32_t k = 0; k < kFuzzPayloadWords; ++k) init[k] = a + k * 0x01000193u;
  }
  p.traceInit = {static_cast<uint32_t>(rng.next()), static_cast<uint32_t>(rng.next())};
  // Every lane's rays: determinate for the traces, anything valid for a recorded miss (nothing is traced).
  p.rays.assign(size_t(kFuzzLanes) * std::max(p.raysPerLane, 1u), Ray{});
  p.hits.assign(p.rays.size(), FuzzHitInput{});
  forEachRay(p.body, 0, 0, 1, [&](const Stmt& s, uint32_t slot) {
    for (uint32_t lane = 0; lane < kFuzzLanes; ++lane) {
      std::optional<Ray> r = pickRay(rng, s.literal, s.args, s.op != Op::RecordMiss, p.skipsPrimitives);
      if (!r) {  // pointing away from everything: a certain miss
        r = s.args;
        r->origin = {20, 20, 5};
        r->direction = {0, 0, 1};
        r->tMin = 0;
        r->tMax = 1000;
      }
      // Only the trace's Miss Index is masked to 16 bits by the texts (SPV OpHitObjectTraceRayEXT); record-miss
      // encodes the index it is given, so it gets a miss record's.
      if (s.op == Op::RecordMiss) r->missIndex &= 0xFFFF;
      // Record-hit wants a ray that hits: a few more draws for one (a lane left without records an empty object).
      const bool records = s.op == Op::RecordHit || s.op == Op::RecordFromQuery;
      HitRecord h;
      if (records) h = referenceOutcome(*r);
      for (int k = 0; records && !h.hit && k < 8; ++k) {
        const glm::vec3 at = quadPoint(rng);  // aimed at the quad, the triangles a query can commit
        if (std::optional<Ray> again = pickRay(rng, s.literal, s.args, true, p.skipsPrimitives, &at)) {
          r = again;
          h = referenceOutcome(*r);
        }
      }
      const size_t at = size_t(lane) * p.raysPerLane + slot;
      p.rays[at] = *r;
      if (records && h.hit) {
        FuzzHitInput& in = p.hits[at];
        in.instanceId = static_cast<int32_t>(h.instanceIndex);
        in.primitiveId = static_cast<int32_t>(h.primitiveIndex);
        in.geometryIndex = static_cast<int32_t>(h.geometryIndex);
        in.hitKind = h.hitKind;
        in.t = static_cast<float>(h.t);
        for (uint32_t k = 0; k < 3; ++k) in.attributes[k] = k < h.attributeCount ? static_cast<float>(h.attributes[k]) : 0.0f;
        in.sbtRecordIndex = h.sbtRecordIndex ^ s.value;
        in.valid = 1;
      }
    }
  });
  return p;
}

namespace {

std::string hex(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%Xu", v);
  return b;
}

struct Emitter {
  const Program& p;
  Dialect d;
  std::string out;

  struct Space {
    uint32_t rayBase = 0, rayStride = 0, wordBase = 0, wordStride = 0;
    bool loop = false;
  };

  std::string ray(const Space& sp, uint32_t rel) const {
    std::string e = "rayBase + " + std::to_string(sp.rayBase + rel) + "u";
    if (sp.loop) e += " + i0 * " + std::to_string(sp.rayStride) + "u";
    return e;
  }
  std::string word(const Space& sp, uint32_t rel) const {
    std::string e = "outBase + " + std::to_string(sp.wordBase + rel) + "u";
    if (sp.loop) e += " + i0 * " + std::to_string(sp.wordStride) + "u";
    return e;
  }
  static std::string h(uint32_t k) { return "h" + std::to_string(k); }
  void line(int indent, const std::string& text) { out += std::string(2 * indent, ' ') + text + "\n"; }

  std::string hintExpr(const Stmt& s) const {
    switch (s.hint) {
      case HintExpr::Constant: return hex(s.hintValue);
      case HintExpr::Lane: return "lane";
      case HintExpr::PrimitiveIndex: return "uint(hoGetPrimitiveIndex(" + h(s.object) + "))";
      case HintExpr::LaneHash: return "(lane * " + hex(s.hintValue | 1) + ")";
    }
    return "0u";
  }
  std::string hintArgs(const Stmt& s) const { return hintExpr(s) + ", " + std::to_string(s.bits) + "u"; }
  std::string arg(const Stmt& s, uint32_t bit, uint32_t value, const char* field) const {
    return (s.literal & bit) ? hex(value) : std::string("r.") + field;
  }
  std::string traceArgs(const Stmt& s) const {
    return "tlas, " + arg(s, kLitFlags, s.args.flags, "flags") + ", " + arg(s, kLitCull, s.args.cullMask, "cullMask") +
           ", " + arg(s, kLitOffset, s.args.sbtOffset, "sbtOffset") + ", " + arg(s, kLitStride, s.args.sbtStride, "sbtStride") +
           ", " + arg(s, kLitMiss, s.args.missIndex, "missIndex") + ", r.origin, r.tMin, r.direction, r.tMax";
  }
  void dumpPayload(int in, const Space& sp, const Stmt& s) {
    line(in, "for (uint k = 0u; k < kFuzzPayloadWords; ++k) outWords[" + word(sp, s.word) + " + k] = p" +
                 std::to_string(s.payload) + ".w[k];");
  }
  void reorder(int in, const Stmt& s) {
    if (s.reorder == ReorderForm::Hinted) line(in, "reorderThread(" + h(s.object) + ", " + hintArgs(s) + ");");
    else line(in, "reorderThread(" + h(s.object) + ");");
  }

  void getter(int in, const Space& sp, const Stmt& s) {
    const std::string o = h(s.object), w = word(sp, s.word);
    const auto put = [&](uint32_t k, const std::string& v) { line(in, "outWords[" + w + " + " + std::to_string(k) + "u] = " + v + ";"); };
    const auto vec = [&](const std::string& call) {
      line(in, "{");
      line(in + 1, "const vec3 v = " + call + "(" + o + ");");
      for (uint32_t k = 0; k < 3; ++k) line(in + 1, "outWords[" + w + " + " + std::to_string(k) + "u] = floatBitsToUint(v[" + std::to_string(k) + "]);");
      line(in, "}");
    };
    const auto mat = [&](const std::string& call) {
      line(in, "{");
      line(in + 1, "const mat4x3 m = " + call + "(" + o + ");");
      line(in + 1, "for (uint c = 0u; c < 4u; ++c)");
      line(in + 2, "for (uint r = 0u; r < 3u; ++r) outWords[" + w + " + c * 3u + r] = floatBitsToUint(m[c][r]);");
      line(in, "}");
    };
    switch (s.getter) {
      case Getter::IsHit: put(0, "hoIsHit(" + o + ") ? 1u : 0u"); break;
      case Getter::IsMiss: put(0, "hoIsMiss(" + o + ") ? 1u : 0u"); break;
      case Getter::IsEmpty: put(0, "hoIsEmpty(" + o + ") ? 1u : 0u"); break;
      case Getter::RayTMin: put(0, "floatBitsToUint(hoGetRayTMin(" + o + "))"); break;
      case Getter::RayTMax: put(0, "floatBitsToUint(hoGetRayTMax(" + o + "))"); break;
      case Getter::RayFlags:
        if (d == Dialect::Ext) put(0, "hoGetRayFlags(" + o + ")");
        else line(in, "// ray_flags: EXT only");
        break;
      case Getter::WorldOrigin: vec("hoGetWorldRayOrigin"); break;
      case Getter::WorldDirection: vec("hoGetWorldRayDirection"); break;
      case Getter::ObjectOrigin: vec("hoGetObjectRayOrigin"); break;
      case Getter::ObjectDirection: vec("hoGetObjectRayDirection"); break;
      case Getter::ObjectToWorld: mat("hoGetObjectToWorld"); break;
      case Getter::WorldToObject: mat("hoGetWorldToObject"); break;
      case Getter::CustomIndex: put(0, "uint(hoGetInstanceCustomIndex(" + o + "))"); break;
      case Getter::InstanceId: put(0, "uint(hoGetInstanceId(" + o + "))"); break;
      case Getter::GeometryIndex: put(0, "uint(hoGetGeometryIndex(" + o + "))"); break;
      case Getter::PrimitiveIndex: put(0, "uint(hoGetPrimitiveIndex(" + o + "))"); break;
      case Getter::HitKind: put(0, "hoGetHitKind(" + o + ")"); break;
      case Getter::Attributes:
        line(in, "{");
        line(in + 1, "vec3 a;");
        line(in + 1, "if (isTriangleKind(hoGetHitKind(" + o + "))) {");
        line(in + 2, "hoGetAttributes(" + o + ", 0);");
        line(in + 2, "a = vec3(triangleAttributes, 0.0);");
        line(in + 1, "} else {");
        line(in + 2, "hoGetAttributes(" + o + ", 1);");
        line(in + 2, "a = sphereAttributes;");
        line(in + 1, "}");
        for (uint32_t k = 0; k < 3; ++k) line(in + 1, "outWords[" + w + " + " + std::to_string(k) + "u] = floatBitsToUint(a[" + std::to_string(k) + "]);");
        line(in, "}");
        break;
      case Getter::SbtIndex: put(0, "hoGetSbtRecordIndex(" + o + ")"); break;
      case Getter::RecordHandle:
        // An empty object names no record: its handle is not read through.
        line(in, "if (hoIsEmpty(" + o + ")) outWords[" + w + "] = kFuzzNoRecord;");
        line(in, "else outWords[" + w + "] = ShaderRecordRef(hoGetShaderRecordBufferHandle(" + o + ")).id;");
        break;
    }
  }

  std::string cond(const Stmt& s) const {
    switch (s.cond) {
      case Cond::Control: return "ctrl[" + std::to_string(s.condA) + "] != 0u";
      case Cond::LaneMod: return "lane % " + std::to_string(s.condA) + "u == " + std::to_string(s.condB) + "u";
      case Cond::IsHit: return "hoIsHit(" + h(s.condA) + ")";
      case Cond::IsMiss: return "hoIsMiss(" + h(s.condA) + ")";
      case Cond::NotEmpty: return "!hoIsEmpty(" + h(s.condA) + ")";
      case Cond::LoopParity: return "((i0 + lane) & 1u) == " + std::to_string(s.condA) + "u";
    }
    return "true";
  }

  void block(int in, const Space& sp, const std::vector<Stmt>& body) {
    for (const Stmt& s : body) statement(in, sp, s);
  }

  void statement(int in, const Space& sp, const Stmt& s) {
    const std::string o = h(s.object), loc = std::to_string(s.payload);
    const bool ext = d == Dialect::Ext;
    switch (s.op) {
      case Op::RecordEmpty: line(in, "hoRecordEmpty(" + o + ");"); break;
      case Op::Trace:
        line(in, "{");
        line(in + 1, "const RayInput r = rays[" + ray(sp, s.ray) + "];");
        line(in + 1, "hoTraceRay(" + o + ", " + traceArgs(s) + ", " + loc + ");");
        line(in + 1, "outWords[" + word(sp, s.word) + "] = " + (s.payload == 2 ? "pt.x" : "p" + loc + ".w[0]") + ";");
        line(in, "}");
        break;
      case Op::RecordMiss:
        line(in, "{");
        line(in + 1, "const RayInput r = rays[" + ray(sp, s.ray) + "];");
        line(in + 1, "hoRecordMiss(" + o + ", " + arg(s, kLitFlags, s.args.flags, "flags") + ", " +
                         arg(s, kLitMiss, s.args.missIndex, "missIndex") + ", r.origin, r.tMin, r.direction, r.tMax);");
        line(in, "}");
        break;
      case Op::SetIndex:
        if (ext) line(in, "if (!hoIsEmpty(" + o + ")) hoSetSbtRecordIndex(" + o + ", hoGetSbtRecordIndex(" + o + ") ^ " + hex(s.value) + ");");
        else line(in, "// set-index: EXT only");
        break;
      case Op::Get: getter(in, sp, s); break;
      case Op::Reorder:
        if (s.reorder == ReorderForm::Hint) line(in, "reorderThread(" + hintArgs(s) + ");");
        else if (s.reorder == ReorderForm::Object) line(in, "reorderThread(" + o + ");");
        else line(in, "reorderThread(" + o + ", " + hintArgs(s) + ");");
        break;
      case Op::Execute:
        line(in, "hoExecute(" + o + ", " + loc + ");");
        dumpPayload(in, sp, s);
        break;
      case Op::ReorderExecute:
        if (ext) {
          line(in, "hoReorderExecute(" + o + ", " + (s.reorder == ReorderForm::Hinted ? hintArgs(s) + ", " : "") + loc + ");");
        } else {
          reorder(in, s);
          line(in, "hoExecute(" + o + ", " + loc + ");");
        }
        dumpPayload(in, sp, s);
        break;
      case Op::TraceReorderExecute:
        line(in, "{");
        line(in + 1, "const RayInput r = rays[" + ray(sp, s.ray) + "];");
        if (ext) {
          line(in + 1, "hoTraceReorderExecute(" + o + ", " + traceArgs(s) + ", " +
                           (s.reorder == ReorderForm::Hinted ? hintArgs(s) + ", " : "") + loc + ");");
        } else {
          line(in + 1, "hoTraceRay(" + o + ", " + traceArgs(s) + ", " + loc + ");");
          reorder(in + 1, s);
          line(in + 1, "hoExecute(" + o + ", " + loc + ");");
        }
        line(in, "}");
        dumpPayload(in, sp, s);
        break;
      case Op::RecordHit:
        line(in, "{");
        line(in + 1, "const RayInput r = rays[" + ray(sp, s.ray) + "];");
        if (ext) {
          // EXT has no record-hit: the trace that makes that hit, then the index as NV's WithIndex names it.
          line(in + 1, "hoTraceRay(" + o + ", tlas, r.flags, r.cullMask, r.sbtOffset, r.sbtStride, r.missIndex, r.origin, "
                       "r.tMin, r.direction, r.tMax, 2);");
          if (s.value) line(in + 1, "if (!hoIsEmpty(" + o + ")) hoSetSbtRecordIndex(" + o + ", hoGetSbtRecordIndex(" + o + ") ^ " + hex(s.value) + ");");
        } else {
          line(in + 1, "const FuzzHitInput hi = hitInputs[" + ray(sp, s.ray) + "];");
          const std::string head = "(" + o + ", tlas, hi.instanceId, hi.primitiveId, hi.geometryIndex, hi.hitKind, ";
          const std::string index = s.value ? "hi.sbtRecordIndex, " : "r.sbtOffset & 0xFu, r.sbtStride & 0xFu, ";
          const std::string call = s.value ? "hoRecordHitWithIndex" : "hoRecordHit";
          const std::string tail = "r.origin, r.tMin, r.direction, hi.t, ";
          line(in + 1, "if (hi.valid == 0u) {");
          line(in + 2, "hoRecordEmpty(" + o + ");");
          line(in + 1, "} else if (isTriangleKind(hi.hitKind)) {");
          line(in + 2, "triangleAttributes = hi.attributes.xy;");
          line(in + 2, call + head + index + tail + "0);");
          line(in + 1, "} else {");
          line(in + 2, "sphereAttributes = hi.attributes;");
          line(in + 2, call + head + index + tail + "1);");
          line(in + 1, "}");
        }
        line(in, "}");
        break;
      case Op::RecordFromQuery:
        line(in, "{");
        line(in + 1, "const RayInput r = rays[" + ray(sp, s.ray) + "];");
        line(in + 1, "const FuzzHitInput hi = hitInputs[" + ray(sp, s.ray) + "];");
        line(in + 1, "if (hi.valid == 0u) {");
        line(in + 2, "hoRecordEmpty(" + o + ");");
        line(in + 1, "} else {");
        if (ext) {
          // A query that confirms every candidate (its ray skips AABBs: triangles only), recorded naming a record.
          line(in + 2, "rayQueryEXT q;");
          line(in + 2, "rayQueryInitializeEXT(q, tlas, r.flags, r.cullMask, r.origin, r.tMin, r.direction, r.tMax);");
          line(in + 2, "while (rayQueryProceedEXT(q)) rayQueryConfirmIntersectionEXT(q);");
          line(in + 2, "hoRecordFromQuery(" + o + ", q, hi.sbtRecordIndex, 0);");
        } else {
          // NV has no queries: the trace of that ray (the record its hit names).
          line(in + 2, "hoTraceRay(" + o + ", tlas, r.flags, r.cullMask, r.sbtOffset, r.sbtStride, r.missIndex, r.origin, "
                       "r.tMin, r.direction, r.tMax, 2);");
        }
        line(in + 1, "}");
        line(in, "}");
        break;
      case Op::SetPayload:
        line(in, (s.payload == 2 ? std::string("pt.x") : "p" + loc + ".w[0]") + " = " + hex(s.value) + ";");
        break;
      case Op::If:
        line(in, "if (" + cond(s) + ") {");
        block(in + 1, sp, s.body);
        if (!s.orElse.empty()) {
          line(in, "} else {");
          block(in + 1, sp, s.orElse);
        }
        line(in, "}");
        break;
      case Op::Loop: {
        const std::string n = std::to_string(s.count) + "u";
        line(in, "for (uint i0 = 0u; i0 < " + (s.divergentCount ? "1u + lane % " + n : n) + "; ++i0) {");
        Space inner{sp.rayBase + s.ray, s.bodyRays, sp.wordBase + s.word, s.bodyWords, true};
        block(in + 1, inner, s.body);
        line(in, "}");
        break;
      }
    }
  }
};

}  // namespace

std::string emitBody(const Program& p, Dialect d) {
  Emitter e{p, d, {}};
  std::string decl = "HitObject";
  for (uint32_t k = 0; k < p.objects; ++k) decl += (k ? ", h" : " h") + std::to_string(k);
  e.line(1, decl + ";");
  for (uint32_t k = 0; k < p.objects; ++k) e.line(1, "hoRecordEmpty(h" + std::to_string(k) + ");");
  for (uint32_t j = 0; j < 2; ++j)
    e.line(1, "for (uint k = 0u; k < kFuzzPayloadWords; ++k) p" + std::to_string(j) + ".w[k] = " +
                  hex(p.payloadInit[j][0]) + " + k * 0x01000193u;");
  e.line(1, "pt = uvec2(" + hex(p.traceInit[0]) + ", " + hex(p.traceInit[1]) + ");");
  e.block(1, {}, p.body);
  return e.out;
}

}  // namespace ser::fuzz
