// The SER program fuzzer (issue 28): a seeded, typed generator of ray-generation hit-object programs over the
// fuzz scene (scene.h), their GLSL in both dialects, and (interpret.h) their expected words from the CPU
// reference model. The same seed gives the same program everywhere: the generator draws only from Rng
// (splitmix64, written out), never from <random>'s distributions, whose output differs between libraries.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "framework/core/case_params.h"
#include "framework/scene/scene.h"
#include "shaders/fuzz.h"

namespace ser::fuzz {

// splitmix64 (Steele, Lea, Flood 2014): one 64-bit state, fixed arithmetic.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t next();
  uint32_t below(uint32_t n) { return static_cast<uint32_t>(next() % n); }
  bool percent(uint32_t p) { return below(100) < p; }
  // A float in [lo, hi) on a grid of 2^-24 of the range: exact, the same on every machine.
  float uniform(float lo, float hi) { return lo + (hi - lo) * (static_cast<float>(next() >> 40) * 0x1p-24f); }

 private:
  uint64_t state_;
};

enum class Op {
  RecordEmpty,
  Trace,                // hitObjectTraceRay
  RecordMiss,           // hitObjectRecordMiss
  SetIndex,             // EXT: hitObjectSetShaderBindingTableRecordIndexEXT(h, index ^ value), on non-empty objects
  Get,                  // one getter, its words to the output
  Reorder,              // reorderThread in one of its three forms
  Execute,              // hitObjectExecuteShader, then the payload's words to the output
  ReorderExecute,       // EXT fused hitObjectReorderExecuteEXT (NV: reorderThread then execute)
  TraceReorderExecute,  // EXT fused hitObjectTraceReorderExecuteEXT (NV: trace, reorderThread, execute)
  SetPayload,           // a payload's word 0 set to a constant
  If,
  Loop,
  RecordHit,  // NV hitObjectRecordHitNV (value 0) or ...WithIndexNV (index ^ value); EXT: trace, and set-index
  // EXT hitObjectRecordFromQueryEXT of a ray query that confirms every triangle (its ray skips AABBs), naming the
  // hit's record (xor value); NV, which has no queries: the trace of that ray. Only in programs whose rays may skip
  // primitives (Program::skipsPrimitives), so a case's features follow from the seed's first draw.
  RecordFromQuery,
};
// Statements that read a ray slot of the lane.
inline bool usesRay(Op op) {
  return op == Op::Trace || op == Op::RecordMiss || op == Op::TraceReorderExecute || op == Op::RecordHit ||
         op == Op::RecordFromQuery;
}

enum class Getter {
  IsHit, IsMiss, IsEmpty, RayTMin, RayTMax, RayFlags, WorldOrigin, WorldDirection, ObjectOrigin, ObjectDirection,
  ObjectToWorld, WorldToObject, CustomIndex, InstanceId, GeometryIndex, PrimitiveIndex, HitKind, Attributes,
  SbtIndex, RecordHandle,
};
inline constexpr uint32_t kGetterCount = 20;
const char* getterName(Getter g);
uint32_t getterWords(Getter g);

// reorderThread(hint, bits), reorderThread(h), reorderThread(h, hint, bits); the fused forms take None or Hinted.
enum class ReorderForm { Hint, Object, ObjectHint, None, Hinted };
enum class HintExpr { Constant, Lane, PrimitiveIndex, LaneHash };
// If conditions: a control word (dynamically uniform), the lane (divergent), the object's state (divergent),
// the loop counter (divergent, in loops only).
enum class Cond { Control, LaneMod, IsHit, IsMiss, NotEmpty, LoopParity };

// The trace arguments that are GLSL literals (the same in every lane) rather than read from the lane's ray.
enum LiteralArg : uint32_t { kLitFlags = 1, kLitCull = 2, kLitOffset = 4, kLitStride = 8, kLitMiss = 16 };

struct Stmt {
  Op op = Op::RecordEmpty;
  uint32_t object = 0;   // the hit object variable h<object>
  uint32_t payload = 0;  // 0 p0, 1 p1 (executable), 2 pt (a uvec2, traces only)
  Getter getter = Getter::IsHit;
  ReorderForm reorder = ReorderForm::None;
  HintExpr hint = HintExpr::Constant;
  uint32_t hintValue = 0, bits = 0;
  uint32_t value = 0;      // SetIndex: the xor; SetPayload: the word
  uint32_t literal = 0;    // LiteralArg bits (trace-like)
  Ray args;                // the literal arguments' values (trace-like)
  uint32_t ray = 0;        // the ray slot, relative to the enclosing loop's iteration
  uint32_t word = 0;       // the first output word, relative likewise
  Cond cond = Cond::Control;
  uint32_t condA = 0, condB = 0;
  uint32_t count = 0;      // Loop: iterations (the most, when divergent)
  bool divergentCount = false;  // Loop: 1 + lane % count iterations
  uint32_t bodyRays = 0, bodyWords = 0;  // Loop: per iteration
  std::vector<Stmt> body, orElse;
};

struct Program {
  uint64_t seed = 0;
  uint32_t objects = 0;
  uint32_t raysPerLane = 0, wordsPerLane = 0;
  std::vector<Stmt> body;
  std::vector<Ray> rays;  // kFuzzLanes * raysPerLane, lane-major
  std::vector<FuzzHitInput> hits;  // rays' twins: what record-hit is given (valid only at its slots)
  std::vector<uint32_t> control;
  std::array<std::array<uint32_t, 21>, 2> payloadInit{};  // p0, p1
  std::array<uint32_t, 2> traceInit{};                     // pt
  bool skipsPrimitives = false;  // its rays may carry SkipTriangles or SkipAABBs (rayTraversalPrimitiveCulling)
};

Program generate(uint64_t seed);
// Calls f(statement, absolute ray slot) for every ray slot a statement of `body` uses (usesRay), loops unrolled:
// `base` and `stride` place the enclosing loop's iterations, of which there are `iterations` (top level: 0, 0, 1).
void forEachRay(const std::vector<Stmt>& body, uint32_t base, uint32_t stride, uint32_t iterations,
                const std::function<void(const Stmt&, uint32_t)>& f);
// generate(seed).skipsPrimitives, from the seed's first draw alone (what a case needs of the device).
bool skipsPrimitives(uint64_t seed);
// The statements of main() in `d` (shaders/fuzz.rgen's BODY): fused forms and set-index spelled as NV has them.
std::string emitBody(const Program& p, Dialect d);

}  // namespace ser::fuzz
