// The interpreted form runs what the compiled body runs: for every lane of many seeds, the instructions
// fuzz_vm.rgen would execute (walkEncoded) are the statements the GLSL body would, in order, with the same ray
// slots and output words (a walk of the statement tree written here as emitBody's loops and ifs read).
#include <gtest/gtest.h>

#include <array>

#include "framework/fuzz/bytecode.h"
#include "framework/fuzz/program.h"
#include "framework/fuzz/scene.h"
#include "shaders/fuzz.h"
#include "shaders/fuzz_vm.h"

namespace ser::fuzz {
namespace {

struct TreeWalk {
  const Program& p;
  Dialect d;
  bool raygen;
  uint32_t lane;
  std::vector<Step> steps;
  std::array<int, 3> kind{0, 0, 0};  // 0 empty, 1 hit, 2 miss
  uint32_t iteration = 0;

  bool hits(uint32_t slot) const { return referenceOutcome(p.rays[size_t(lane) * p.raysPerLane + slot]).hit; }

  struct Space {
    uint32_t rays = 0, rayStride = 0, words = 0, wordStride = 0;
  };
  void block(const Space& sp, const std::vector<Stmt>& body) {
    for (const Stmt& s : body) statement(sp, s);
  }
  void statement(const Space& sp, const Stmt& s) {
    const bool ext = d == Dialect::Ext, fused = ext && raygen;
    const uint32_t ray = sp.rays + s.ray + iteration * sp.rayStride, word = sp.words + s.word + iteration * sp.wordStride;
    const uint32_t o = s.object;
    switch (s.op) {
      case Op::RecordEmpty: kind[o] = 0; steps.push_back({kVmRecordEmpty, o, kVmNoWord, kVmNoWord}); break;
      case Op::Trace: kind[o] = hits(ray) ? 1 : 2; steps.push_back({kVmTrace, o, ray, word}); break;
      case Op::RecordMiss: kind[o] = 2; steps.push_back({kVmRecordMiss, o, ray, kVmNoWord}); break;
      case Op::SetIndex:
        if (ext) steps.push_back({kVmSetIndex, o, kVmNoWord, kVmNoWord});
        break;
      case Op::Get:
        if (ext || s.getter != Getter::RayFlags) steps.push_back({kVmGet, o, kVmNoWord, word});
        break;
      case Op::Reorder:
        if (raygen) steps.push_back({kVmReorder, o, kVmNoWord, kVmNoWord});
        break;
      case Op::Execute: steps.push_back({kVmExecute, o, kVmNoWord, word}); break;
      case Op::ReorderExecute:
        if (fused) steps.push_back({kVmReorderExecute, o, kVmNoWord, word});
        else {
          if (raygen) steps.push_back({kVmReorder, o, kVmNoWord, kVmNoWord});
          steps.push_back({kVmExecute, o, kVmNoWord, word});
        }
        break;
      case Op::TraceReorderExecute:
        kind[o] = hits(ray) ? 1 : 2;
        if (fused) steps.push_back({kVmTraceReorderExecute, o, ray, word});
        else {
          steps.push_back({kVmTrace, o, ray, kVmNoWord});
          if (raygen) steps.push_back({kVmReorder, o, kVmNoWord, kVmNoWord});
          steps.push_back({kVmExecute, o, kVmNoWord, word});
        }
        break;
      case Op::SetPayload: steps.push_back({kVmSetPayload, o, kVmNoWord, kVmNoWord}); break;
      case Op::RecordHit:
        kind[o] = hits(ray) ? 1 : ext ? 2 : 0;
        steps.push_back({kVmRecordHit, o, ray, kVmNoWord});
        break;
      case Op::RecordFromQuery:
        kind[o] = hits(ray) ? 1 : 0;
        steps.push_back({kVmRecordFromQuery, o, ray, kVmNoWord});
        break;
      case Op::If: {
        const bool taken = s.cond == Cond::Control  ? p.control[s.condA] != 0
                           : s.cond == Cond::LaneMod ? lane % s.condA == s.condB
                           : s.cond == Cond::IsHit   ? kind[s.condA] == 1
                           : s.cond == Cond::IsMiss  ? kind[s.condA] == 2
                           : s.cond == Cond::NotEmpty ? kind[s.condA] != 0
                                                      : ((iteration + lane) & 1) == s.condA;
        block(sp, taken ? s.body : s.orElse);
        break;
      }
      case Op::Loop: {
        const Space inner{sp.rays + s.ray, s.bodyRays, sp.words + s.word, s.bodyWords};
        const uint32_t n = s.divergentCount ? 1 + lane % s.count : s.count;
        for (iteration = 0; iteration < n; ++iteration) block(inner, s.body);
        iteration = 0;
        break;
      }
    }
  }
};

TEST(FuzzVm, EncodedProgramsRunTheCompiledBodysStatements) {
  size_t steps = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    const Program p = generate(seed);
    for (Dialect d : {Dialect::Ext, Dialect::Nv})
      for (const bool raygen : {true, false}) {
      const std::vector<uint32_t> code = encode(p, d, raygen);
      ASSERT_EQ(code.size() % kFuzzVmWords, 0u);
      for (uint32_t lane = 0; lane < kFuzzLanes; ++lane) {
        TreeWalk tree{p, d, raygen, lane, {}};
        tree.block({}, p.body);
        const std::vector<Step> vm = walkEncoded(code, d, p.control, lane, [&](uint32_t slot) { return tree.hits(slot); });
        ASSERT_EQ(vm, tree.steps) << "seed " << seed << " lane " << lane;
        steps += vm.size();
      }
    }
  }
  EXPECT_GT(steps, 100000u);  // the seeds exercise the walk, loops and branches included
}

TEST(FuzzVm, EachStatementWritesItsOwnWordsInsideTheLanes) {
  for (uint64_t seed = 1; seed <= 100; ++seed) {
    const Program p = generate(seed);
    const std::vector<uint32_t> code = encode(p, Dialect::Ext);
    for (uint32_t lane = 0; lane < kFuzzLanes; lane += 7) {
      std::vector<int> written(p.wordsPerLane, 0);
      const auto hits = [&](uint32_t slot) { return referenceOutcome(p.rays[size_t(lane) * p.raysPerLane + slot]).hit; };
      for (const Step& s : walkEncoded(code, Dialect::Ext, p.control, lane, hits)) {
        if (s.ray != kVmNoWord) {
          EXPECT_LT(s.ray, std::max(p.raysPerLane, 1u)) << seed;
        }
        if (s.word == kVmNoWord) continue;
        ASSERT_LT(s.word, p.wordsPerLane) << seed;
        if (s.op == kVmExecute || s.op == kVmReorderExecute || s.op == kVmTraceReorderExecute) {
          EXPECT_LE(s.word + kFuzzPayloadWords, p.wordsPerLane) << seed;  // the whole payload
        }
        EXPECT_EQ(written[s.word]++, 0) << "seed " << seed << " word " << s.word;
      }
    }
  }
}

TEST(FuzzVm, MalformedCodeIsRefusedNotRunForever) {
  std::vector<uint32_t> loop(2 * kFuzzVmWords, 0);
  loop[kVmOp] = kVmJump;  // jumps to itself
  loop[kVmRay] = 0;
  EXPECT_THROW(walkEncoded(loop, Dialect::Ext, {}, 0, [](uint32_t) { return false; }), std::logic_error);
  std::vector<uint32_t> unknown(kFuzzVmWords, 0);
  unknown[kVmOp] = 99;
  EXPECT_THROW(walkEncoded(unknown, Dialect::Ext, {}, 0, [](uint32_t) { return false; }), std::logic_error);
}

}  // namespace
}  // namespace ser::fuzz
