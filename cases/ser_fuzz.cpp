// ser.<dialect>.fuzz.seed_<n>: generated hit-object programs (framework/fuzz, issue 28). Seed n gives one program
// (both dialects from it: EXT's fused forms and set-index spelled as NV has them, or left out) of 32 lanes over
// the fuzz scene; every getter value and every executed shader's payload words it writes is checked against
// the program run on the CPU against the reference model (framework/fuzz/interpret.h), each under its source.
// Seeds: kFuzzCiSeeds (the full tier), or SER_FUZZ_SEEDS=FIRST[:COUNT] (runner/run --fuzz) in their place.
// ser.<dialect>.fuzz_vm.seed_<first>.programs_<n>: the same programs interpreted (framework/fuzz/bytecode.h), n of
// them in one dispatch of one pipeline, each checked as its compiled twin is; seeds kFuzzVmCiSeeds, or the same
// SER_FUZZ_SEEDS range in batches of kFuzzVmBatch.
#include <cstdlib>
#include <string>

#include "framework/capture/scene_program.h"
#include "framework/core/case.h"
#include "framework/core/session.h"
#include "framework/engine/ray_dispatch.h"
#include "framework/fuzz/bytecode.h"
#include "framework/fuzz/interpret.h"
#include "framework/fuzz/program.h"
#include "framework/fuzz/scene.h"
#include "framework/ser/probe.h"
#include "shaders/fuzz.h"
#include "shaders/fuzz_vm.h"

namespace ser {
namespace {

// The seeds CI runs (runner/test: the full tier on lavapipe through the layer).
constexpr uint64_t kFuzzCiFirst = 1, kFuzzCiSeeds = 5;
// Interpreted: 2,000 programs a dialect in CI; 1,000 programs a dispatch (32,000 lanes).
constexpr uint64_t kFuzzVmCiSeeds = 2000, kFuzzVmBatch = 1000;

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

// Primitive culling where the program's rays may skip triangles or AABBs (raytraversal.adoc, Ray Primitive Culling).
FeatureSet fuzzFeatures(bool skips, Dialect d) {
  FeatureSet f{Feature::RayTracingPipeline, dialectFeature(d)};
  if (skips) f.add(Feature::PrimitiveCulling);
  return f;
}

Result runFuzz(Session& session, uint64_t seed, Dialect d) {
  const fuzz::Program p = fuzz::generate(seed);
  const Scene& scene = fuzz::fuzzScene();
  RayDispatch x;
  x.features = fuzzFeatures(p.skipsPrimitives, d);
  x.program = fuzzProgram(p, d);
  x.scene = &scene;
  x.buffers = sceneInputs(scene);
  x.buffers[0] = BufferSpec::input(1, p.rays);  // the lanes' rays in place of the scene's
  const size_t words = size_t(kFuzzLanes) * p.wordsPerLane;
  x.buffers.push_back(BufferSpec::output(5, words * 4, 0xA5));
  x.buffers.push_back(BufferSpec::input(6, p.control));
  x.sbt = sceneSbtFor(x.program, scene);
  x.launch.width = kFuzzLanes;
  const DispatchOutputs& out = dispatch(session, x);
  Expectations e("lane");
  auto stats = std::make_shared<ErrorStats>();
  fuzz::checkProgram(p, d, out.read<uint32_t>(5, words), e, *stats);
  Result r = e.result();
  r.message = "seed " + std::to_string(seed) + " (" + std::to_string(p.body.size()) + " statements, " +
              std::to_string(p.raysPerLane) + " rays and " + std::to_string(p.wordsPerLane) +
              " words a lane; replay: runner/run --fuzz " + std::to_string(seed) + " --filter 'ser." + dialectName(d) +
              ".fuzz.*'): " + r.message;
  r.errors = stats;
  return r;
}

RayProgram fuzzVmProgram(Dialect d) {
  RayProgram r;
  r.raygen = {VK_SHADER_STAGE_RAYGEN_BIT_KHR, "fuzz_vm.rgen", {{"DIALECT", d == Dialect::Ext ? "EXT" : "NV"}}};
  fuzzShaders(r);
  return r;
}

// Programs first..first+count-1, interpreted in one dispatch: each checked alone (its own expectations), the
// case as strong as its worst program; the message names every program that did not pass and its replay.
Result runFuzzVm(Session& session, uint64_t first, uint64_t count, Dialect d) {
  std::vector<fuzz::Program> programs;
  std::vector<FuzzVmProgram> table;
  std::vector<uint32_t> code, control;
  std::vector<Ray> rays;
  size_t words = 0;
  for (uint64_t seed = first; seed < first + count; ++seed) {
    fuzz::Program p = fuzz::generate(seed);
    const std::vector<uint32_t> c = fuzz::encode(p, d);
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
    control.insert(control.end(), p.control.begin(), p.control.end());
    words += size_t(kFuzzLanes) * p.wordsPerLane;
    table.push_back(t);
    programs.push_back(std::move(p));
  }
  const Scene& scene = fuzz::fuzzScene();
  RayDispatch x;
  x.features = fuzzFeatures(true, d);
  x.program = fuzzVmProgram(d);
  x.scene = &scene;
  x.buffers = sceneInputs(scene);
  x.buffers[0] = BufferSpec::input(1, rays);
  x.buffers.push_back(BufferSpec::output(5, words * 4, 0xA5));
  x.buffers.push_back(BufferSpec::input(6, control));
  x.buffers.push_back(BufferSpec::input(7, code));
  x.buffers.push_back(BufferSpec::input(8, table));
  x.sbt = sceneSbtFor(x.program, scene);
  x.launch.width = kFuzzLanes;
  x.launch.height = static_cast<uint32_t>(count);
  const DispatchOutputs& out = dispatch(session, x);
  const std::vector<uint32_t> all = out.read<uint32_t>(5, words);

  auto stats = std::make_shared<ErrorStats>();
  auto sources = std::make_shared<SourceTally>();
  Status worst = Status::Pass;
  const auto rank = [](Status s) { return s == Status::Fail ? 3 : s == Status::CompatibilityWarning ? 2 : s == Status::QualityWarning ? 1 : 0; };
  std::string failures;
  uint64_t notPassing = 0, checks = 0;
  for (size_t i = 0; i < programs.size(); ++i) {
    const fuzz::Program& p = programs[i];
    const size_t n = size_t(kFuzzLanes) * p.wordsPerLane;
    const std::vector<uint32_t> mine(all.begin() + table[i].outWord, all.begin() + table[i].outWord + n);
    Expectations e("lane");
    fuzz::checkProgram(p, d, mine, e, *stats);
    checks += e.checks();
    Result r = e.result();
    if (r.sources) sources->merge(*r.sources);
    if (r.status == Status::Pass) continue;
    if (rank(r.status) > rank(worst)) worst = r.status;
    if (++notPassing <= 3)
      failures += "; seed " + std::to_string(p.seed) + " " + std::string(statusName(r.status)) + " (replay: runner/run --fuzz " +
                  std::to_string(p.seed) + " --filter 'ser." + dialectName(d) + ".fuzz*'): " + r.message;
  }
  Result r{worst, std::to_string(count) + " interpreted programs (seeds " + std::to_string(first) + ".." +
                      std::to_string(first + count - 1) + "), " + std::to_string(checks) + " checks: " +
                      (notPassing ? std::to_string(notPassing) + " did not pass" + failures : std::string("all pass"))};
  r.errors = stats;
  r.sources = sources;
  return r;
}

// SER_FUZZ_SEEDS=FIRST[:COUNT] (COUNT 1 when left out); malformed: the CI range, and the case list says nothing
// of it, so runner/run --fuzz checks the text before it sets it.
std::pair<uint64_t, uint64_t> fuzzSeeds(uint64_t ciSeeds = kFuzzCiSeeds) {
  const char* v = std::getenv("SER_FUZZ_SEEDS");
  if (!v || !*v) return {kFuzzCiFirst, ciSeeds};
  char* end = nullptr;
  const uint64_t first = std::strtoull(v, &end, 10);
  uint64_t count = 1;
  if (*end == ':') count = std::strtoull(end + 1, &end, 10);
  if (*end || count == 0) return {kFuzzCiFirst, ciSeeds};
  return {first, count};
}

std::vector<Case> fuzzFamily() {
  std::vector<Case> cases;
  const auto [first, count] = fuzzSeeds();
  for (Dialect d : {Dialect::Ext, Dialect::Nv})
    for (uint64_t seed = first; seed < first + count; ++seed) {
      CaseParams params{.dialect = d, .family = "fuzz", .seed = seed};
      cases.push_back({params, fuzzFeatures(fuzz::skipsPrimitives(seed), d), nullptr,
                       [seed, d] { return fuzzProgram(fuzz::generate(seed), d).shaders(); },
                       [seed, d](Session& s) { return runFuzz(s, seed, d); }});
    }
  return cases;
}

std::vector<Case> fuzzVmFamily() {
  std::vector<Case> cases;
  const auto [first, count] = fuzzSeeds(kFuzzVmCiSeeds);
  for (Dialect d : {Dialect::Ext, Dialect::Nv})
    for (uint64_t start = first; start < first + count; start += kFuzzVmBatch) {
      const uint64_t n = std::min(kFuzzVmBatch, first + count - start);
      CaseParams params{.dialect = d, .family = "fuzz_vm", .seed = start, .check = "programs_" + std::to_string(n)};
      cases.push_back({params, fuzzFeatures(true, d), nullptr, [d] { return fuzzVmProgram(d).shaders(); },
                       [start, n, d](Session& s) { return runFuzzVm(s, start, n, d); }});
    }
  return cases;
}

}  // namespace
SER_FAMILY(fuzzFamily);
SER_FAMILY(fuzzVmFamily);
}  // namespace ser
