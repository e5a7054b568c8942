// Generated hit-object programs (framework/fuzz, issue 28), every word checked against the same program run on the
// CPU against the reference model (framework/fuzz/interpret.h), each under its source. Both dialects from one
// program (EXT's fused forms and set-index spelled as NV has them, or left out), 32 lanes over the fuzz scene.
// ser.<dialect>.fuzz.seed_<n>: seed n's program compiled (shaders/fuzz.rgen's BODY); seeds kFuzzCiSeeds.
// ser.<dialect>.fuzz_vm.seed_<first>.programs_<n>: n programs interpreted (framework/fuzz/bytecode.h) by one
// fixed shader in one dispatch, each checked as its compiled twin is; seeds kFuzzVmCiSeeds in batches of
// kFuzzVmBatch. SER_FUZZ_SEEDS=FIRST[:COUNT] (runner/run --fuzz) replaces both ranges; SER_FUZZ_MINIMISE=DIR
// (runner/run --fuzz-minimise) minimises each failing interpreted program into DIR (framework/fuzz/repro.h);
// SER_FUZZ_REPLAY=FILE (runner/run --fuzz-replay) adds ser.<dialect>.fuzz_replay.{compiled,interpreted} and EXT's
// interpreted_from_query, the program of FILE those ways.
#include <cstdlib>
#include <string>

#include "framework/capture/scene_program.h"
#include "framework/core/case.h"
#include "framework/core/session.h"
#include "framework/engine/ray_dispatch.h"
#include "framework/fuzz/bytecode.h"
#include "framework/fuzz/interpret.h"
#include "framework/fuzz/minimise.h"
#include "framework/fuzz/program.h"
#include "framework/fuzz/program_text.h"
#include "framework/fuzz/repro.h"
#include "framework/fuzz/scene.h"
#include "framework/fuzz/seeds.h"
#include "framework/ser/probe.h"
#include "shaders/fuzz.h"
#include "shaders/fuzz_vm.h"

namespace ser {
namespace {

// Interpreted: 1,000 programs a dispatch (32,000 lanes). The seeds: framework/fuzz/seeds.h.
constexpr uint64_t kFuzzVmBatch = 1000;
// Failing programs of one batch that are minimised (each takes a few dozen dispatches of its candidates).
constexpr uint64_t kMinimisedPerBatch = 3;
// Seeds a batch's message lists (all of them, up to this many).
constexpr uint64_t kListedSeeds = 1000;

void fuzzShaders(RayProgram& r) {
  r.miss = {{VK_SHADER_STAGE_MISS_BIT_KHR, "fuzz.rmiss", {}}};
  r.sceneHitGroups = SceneHitGroups{{VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, "fuzz_triangle.rchit", {}},
                                    {VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, "fuzz_sphere.rchit", {}}};
  r.recursionDepth = 1;  // ray generation's traces; the executed shaders trace nothing
}

RayProgram fuzzProgram(const fuzz::Program& p, Dialect d) {
  RayProgram r;
  r.raygen = {VK_SHADER_STAGE_RAYGEN_BIT_KHR, "fuzz.rgen",
              {{"DIALECT", d == Dialect::Ext ? "EXT" : "NV"},
               {"SEED", std::to_string(p.seed)},
               {"RAYS", std::to_string(std::max(p.raysPerLane, 1u))},
               {"WORDS", std::to_string(p.wordsPerLane)},
               {"BODY", fuzz::emitBody(p, d)}}};
  fuzzShaders(r);
  return r;
}

// Where the interpreter runs and whether EXT's record-from-query uses a ray query (else the trace of its ray, as
// NV's: devices without VK_KHR_ray_query, the NVIDIA data-centre GPUs here among them, run the rest).
struct VmForm {
  Stage stage = Stage::Raygen;
  bool queries = false;
};

// The interpreter in `f.stage`: ray generation itself, or the closest-hit (hit group 16) or miss shader (miss
// record 4) a launcher's ray reaches (shaders/fuzz_vm_launch.rgen), one group more before the scene's.
RayProgram fuzzVmProgram(Dialect d, VmForm f = {}) {
  const Stage stage = f.stage;
  RayProgram r;
  const Substitutions dialect{{"DIALECT", d == Dialect::Ext ? "EXT" : "NV"}, {"QUERIES", f.queries ? "1" : "0"}};
  fuzzShaders(r);
  if (stage == Stage::Raygen) {
    r.raygen = {VK_SHADER_STAGE_RAYGEN_BIT_KHR, "fuzz_vm.rgen", dialect};
    return r;
  }
  r.raygen = {VK_SHADER_STAGE_RAYGEN_BIT_KHR, "fuzz_vm_launch.rgen", {{"STAGE", stageName(stage)}}};
  if (stage == Stage::Miss) r.miss.push_back({VK_SHADER_STAGE_MISS_BIT_KHR, "fuzz_vm.rmiss", dialect});
  else
    r.hitGroups.push_back({ShaderModule{VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, "fuzz_vm.rchit", dialect}, std::nullopt,
                           ShaderModule{VK_SHADER_STAGE_INTERSECTION_BIT_KHR, "intersection_sphere.rint", {}}});
  r.recursionDepth = 2;  // the launcher's trace, then the program's
  return r;
}

// Primitive culling where the program's rays may skip triangles or AABBs (raytraversal.adoc, Ray Primitive
// Culling); ray queries where an EXT program may record from one (only programs whose rays may skip primitives
// do: program.h, Op::RecordFromQuery).
FeatureSet fuzzFeatures(bool skips, Dialect d) {
  FeatureSet f{Feature::RayTracingPipeline, dialectFeature(d)};
  if (skips) f.add(Feature::PrimitiveCulling);
  if (skips && d == Dialect::Ext) f.add(Feature::RayQuery);
  return f;
}

// The scene's SBT with the stage's group: its hit groups one group later, and the interpreter's record after
// the scene's (hit record 16 or miss record 4).
SbtDesc fuzzVmSbt(const Scene& scene, Stage stage) {
  SbtDesc sbt = sceneSbt(scene);
  if (stage == Stage::Raygen) return sbt;
  for (SbtRecord& h : sbt.hit) h.group += 1;
  std::vector<uint8_t> id(4, 0);
  if (stage == Stage::Miss) sbt.miss.push_back({2, id});
  else sbt.hit.push_back({2, id});
  return sbt;
}

// The interpreter's device: primitive culling (its programs' rays may skip primitives) and, for the from-query
// form, ray queries.
FeatureSet fuzzVmFeatures(Dialect d, VmForm f) {
  FeatureSet s{Feature::RayTracingPipeline, dialectFeature(d), Feature::PrimitiveCulling};
  if (f.queries) s.add(Feature::RayQuery);
  return s;
}

RayDispatch fuzzDispatch(RayProgram program, FeatureSet features, Stage stage = Stage::Raygen) {
  const Scene& scene = fuzz::fuzzScene();
  RayDispatch x;
  x.features = std::move(features);
  x.program = std::move(program);
  x.scene = &scene;
  x.buffers = sceneInputs(scene);
  x.sbt = stage == Stage::Raygen ? sceneSbtFor(x.program, scene) : fuzzVmSbt(scene, stage);
  x.launch.width = kFuzzLanes;
  return x;
}

// One program's words judged alone; `stats` gathers the float errors.
Result judge(const fuzz::Program& p, Dialect d, const std::vector<uint32_t>& words, ErrorStats& stats, bool raygen = true,
             bool queries = true) {
  Expectations e("lane");
  fuzz::checkProgram(p, d, words, e, stats, raygen, queries);
  return e.result();
}

Result runCompiled(Session& session, const fuzz::Program& p, Dialect d, const std::string& replay) {
  RayDispatch x = fuzzDispatch(fuzzProgram(p, d), fuzzFeatures(p.skipsPrimitives, d));
  x.buffers[0] = BufferSpec::input(1, p.rays);  // the lanes' rays in place of the scene's
  const size_t words = size_t(kFuzzLanes) * p.wordsPerLane;
  x.buffers.push_back(BufferSpec::output(5, words * 4, 0xA5));
  x.buffers.push_back(BufferSpec::input(6, p.control));
  x.buffers.push_back(BufferSpec::input(9, p.hits));
  const DispatchOutputs out = dispatchOnce(session, x);
  auto stats = std::make_shared<ErrorStats>();
  Result r = judge(p, d, out.read<uint32_t>(5, words), *stats);
  r.message = "seed " + std::to_string(p.seed) + " (" + std::to_string(fuzz::statementCount(p.body)) + " statements, " +
              std::to_string(p.raysPerLane) + " rays and " + std::to_string(p.wordsPerLane) + " words a lane; replay: " +
              replay + "): " + r.message;
  r.errors = stats;
  return r;
}

// The programs interpreted in one dispatch, in `stage`: each one's verdict.
std::vector<Result> interpret(Session& session, const std::vector<fuzz::Program>& programs, Dialect d, ErrorStats& stats,
                              VmForm f = {}) {
  const Stage stage = f.stage;
  const bool raygen = stage == Stage::Raygen;
  std::vector<FuzzVmProgram> table;
  std::vector<uint32_t> code, control;
  std::vector<Ray> rays;
  std::vector<FuzzHitInput> hits;  // rays' twins
  size_t words = 0;
  for (const fuzz::Program& p : programs) {
    const std::vector<uint32_t> c = fuzz::encode(p, d, raygen);
    FuzzVmProgram t{};
    t.code = static_cast<uint32_t>(code.size() / kFuzzVmWords);
    t.rays = static_cast<uint32_t>(rays.size());
    t.outWord = static_cast<uint32_t>(words);
    t.control = static_cast<uint32_t>(control.size());
    t.raysPerLane = std::max(p.raysPerLane, 1u);
    t.wordsPerLane = p.wordsPerLane;
    t.p0 = p.payloadInit[0][0];
    t.p1 = p.payloadInit[1][0];
    t.pt0 = p.traceInit[0];
    t.pt1 = p.traceInit[1];
    code.insert(code.end(), c.begin(), c.end());
    rays.insert(rays.end(), p.rays.begin(), p.rays.end());
    hits.insert(hits.end(), p.hits.begin(), p.hits.end());
    control.insert(control.end(), p.control.begin(), p.control.end());
    words += size_t(kFuzzLanes) * p.wordsPerLane;
    table.push_back(t);
  }
  RayDispatch x = fuzzDispatch(fuzzVmProgram(d, f), fuzzVmFeatures(d, f), stage);
  x.buffers[0] = BufferSpec::input(1, rays);
  x.buffers.push_back(BufferSpec::output(5, words * 4, 0xA5));
  x.buffers.push_back(BufferSpec::input(6, control));
  x.buffers.push_back(BufferSpec::input(7, code));
  x.buffers.push_back(BufferSpec::input(8, table));
  x.buffers.push_back(BufferSpec::input(9, hits));
  x.launch.height = static_cast<uint32_t>(programs.size());
  const std::vector<uint32_t> all = dispatchOnce(session, x).read<uint32_t>(5, words);
  std::vector<Result> out;
  for (size_t i = 0; i < programs.size(); ++i) {
    const size_t n = size_t(kFuzzLanes) * programs[i].wordsPerLane;
    out.push_back(judge(programs[i], d, {all.begin() + table[i].outWord, all.begin() + table[i].outWord + n}, stats, raygen,
                        f.queries));
  }
  return out;
}

int rank(Status s) { return s == Status::Fail ? 3 : s == Status::CompatibilityWarning ? 2 : s == Status::QualityWarning ? 1 : 0; }

// Minimises a program whose verdict was `status` (interpreted: each round's candidates in one dispatch) and writes
// the reproduction to dir; returns what to add to the case's message.
std::string minimiseInto(Session& session, const std::string& dir, const fuzz::Program& p, Dialect d, VmForm f,
                         Status status) {
  ErrorStats scratch;
  fuzz::MinimiseStats st;
  const fuzz::Program m = fuzz::minimise(p, [&](const std::vector<fuzz::Program>& c) {
    std::vector<bool> fails;
    for (const Result& r : interpret(session, c, d, scratch, f)) fails.push_back(r.status == status);
    return fails;
  }, &st);
  const Result verdict = interpret(session, {m}, d, scratch, f).front();
  const std::string how = "minimised from " + std::to_string(st.statementsBefore) + " to " + std::to_string(st.statementsAfter) +
                          " statements in " + std::to_string(st.rounds) + " rounds (" + std::to_string(st.candidates) + " candidates)";
  try {
    const std::vector<std::string> files = fuzz::writeReproduction(dir, m, p, d, verdict, how);
    return " [" + how + ": " + files[3] + "; replay: " + fuzz::replayCommand(files[1], d) + "]";
  } catch (const std::exception& e) {
    return " [" + how + "; the reproduction was not written: " + e.what() + "]";
  }
}

// Programs first..first+count-1, interpreted in one dispatch: each checked alone (its own expectations), the
// case as strong as its worst program; the message names every program that did not pass and its replay.
Result runFuzzVm(Session& session, uint64_t first, uint64_t count, Dialect d, VmForm f) {
  std::vector<fuzz::Program> programs;
  for (uint64_t seed = first; seed < first + count; ++seed) programs.push_back(fuzz::generate(seed));
  auto stats = std::make_shared<ErrorStats>();
  const std::vector<Result> results = interpret(session, programs, d, *stats, f);
  const char* minimiseDir = std::getenv("SER_FUZZ_MINIMISE");
  auto sources = std::make_shared<SourceTally>();
  Status worst = Status::Pass;
  std::string failures, seeds;
  uint64_t notPassing = 0, checks = 0;
  for (size_t i = 0; i < programs.size(); ++i) {
    const Result& r = results[i];
    if (r.sources) {
      sources->merge(*r.sources);
      for (const SourceTally::Count& c : r.sources->counts) checks += c.checks;
    }
    if (r.status == Status::Pass) continue;
    if (rank(r.status) > rank(worst)) worst = r.status;
    const uint64_t seed = programs[i].seed;
    if (notPassing < kListedSeeds) seeds += " " + std::to_string(seed);
    if (++notPassing > 3) continue;
    failures += "; seed " + std::to_string(seed) + " " + std::string(statusName(r.status)) + " (replay: runner/run --fuzz " +
                std::to_string(seed) + " --filter 'ser." + dialectName(d) + ".fuzz*')";
    if (minimiseDir && *minimiseDir && notPassing <= kMinimisedPerBatch)
      failures += minimiseInto(session, minimiseDir, programs[i], d, f, r.status);
    failures += ": " + r.message;
  }
  Result r{worst, std::to_string(count) + " interpreted programs in " + stageName(f.stage) +
                      (f.queries ? " with ray queries" : "") + " (seeds " + std::to_string(first) + ".." +
                      std::to_string(first + count - 1) + "), " + std::to_string(checks) + " checks: " +
                      (notPassing ? std::to_string(notPassing) + " did not pass" + failures : std::string("all pass"))};
  // Every seed that did not pass, last, so that runner/compare-runs can set two runs' apart (its three-way report).
  if (notPassing)
    r.message += "\nnot passing: seeds" + seeds + (notPassing > kListedSeeds ? " and " + std::to_string(notPassing - kListedSeeds) + " more" : "");
  r.errors = stats;
  r.sources = sources;
  return r;
}

std::vector<Case> fuzzFamily() {
  std::vector<Case> cases;
  const auto [first, count] = fuzz::seedRange(fuzz::kCiCompiledSeeds);
  for (Dialect d : {Dialect::Ext, Dialect::Nv})
    for (uint64_t seed = first; seed < first + count; ++seed) {
      CaseParams params{.dialect = d, .family = "fuzz", .seed = seed};
      const std::string replay = "runner/run --fuzz " + std::to_string(seed) + " --filter 'ser." + dialectName(d) + ".fuzz.*'";
      cases.push_back({params, fuzzFeatures(fuzz::skipsPrimitives(seed), d), nullptr,
                       [seed, d] { return fuzzProgram(fuzz::generate(seed), d).shaders(); },
                       [seed, d, replay](Session& s) { return runCompiled(s, fuzz::generate(seed), d, replay); }});
    }
  return cases;
}

std::vector<Case> fuzzVmFamily() {
  std::vector<Case> cases;
  const auto [first, count] = fuzz::seedRange(fuzz::kCiInterpretedSeeds);
  for (Dialect d : {Dialect::Ext, Dialect::Nv})
    for (const bool queries : {false, true}) {
      if (queries && d != Dialect::Ext) continue;
      for (const Stage stage : {Stage::Raygen, Stage::ClosestHit, Stage::Miss})
        for (uint64_t start = first; start < first + count; start += kFuzzVmBatch) {
          const uint64_t n = std::min(kFuzzVmBatch, first + count - start);
          const VmForm f{stage, queries};
          CaseParams params{.dialect = d, .family = "fuzz_vm", .seed = start, .check = "programs_" + std::to_string(n)};
          if (queries) params.variant = "from_query";
          if (stage != Stage::Raygen) params.stage = stage;  // ray generation's names stay as they were
          cases.push_back({params, fuzzVmFeatures(d, f), nullptr, [d, f] { return fuzzVmProgram(d, f).shaders(); },
                           [start, n, d, f](Session& s) { return runFuzzVm(s, start, n, d, f); }});
        }
    }
  return cases;
}

// SER_FUZZ_REPLAY=FILE: its program compiled and interpreted, in both dialects. A file that cannot be read makes
// cases that fail saying so (runner/run --fuzz-replay checks it first and exits 5).
std::vector<Case> fuzzReplayFamily() {
  const char* file = std::getenv("SER_FUZZ_REPLAY");
  if (!file || !*file) return {};
  auto program = std::make_shared<fuzz::Program>();
  std::string error;
  try {
    *program = fuzz::readProgramFile(file);
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::vector<Case> cases;
  for (Dialect d : {Dialect::Ext, Dialect::Nv})
    for (const int form : {0, 1, 2}) {  // compiled, interpreted, interpreted with ray queries (EXT)
      if (form == 2 && d != Dialect::Ext) continue;
      const bool compiled = form == 0;
      const VmForm f{Stage::Raygen, form == 2};
      CaseParams params{.dialect = d, .family = "fuzz_replay",
                        .check = compiled ? "compiled" : form == 2 ? "interpreted_from_query" : "interpreted"};
      const std::string replay = fuzz::replayCommand(file, d);
      const FeatureSet features = !error.empty() ? fuzzFeatures(false, d)
                                  : compiled      ? fuzzFeatures(program->skipsPrimitives, d)
                                                  : fuzzVmFeatures(d, f);
      cases.push_back({params, features, nullptr,
                       [program, d, compiled, f, error] {
                         if (!error.empty()) return std::vector<ShaderModule>{};
                         return (compiled ? fuzzProgram(*program, d) : fuzzVmProgram(d, f)).shaders();
                       },
                       [program, d, compiled, f, error, replay](Session& s) {
                         if (!error.empty()) return Result::error(error);
                         if (compiled) return runCompiled(s, *program, d, replay);
                         ErrorStats stats;
                         Result r = interpret(s, {*program}, d, stats, f).front();
                         r.message = "interpreted (replay: " + replay + "): " + r.message;
                         return r;
                       }});
    }
  return cases;
}

}  // namespace
SER_FAMILY(fuzzFamily);
SER_FAMILY(fuzzVmFamily);
SER_FAMILY(fuzzReplayFamily);
}  // namespace ser
