#include "framework/fuzz/bytecode.h"

#include <array>
#include <stdexcept>

#include "shaders/fuzz.h"
#include "shaders/fuzz_vm.h"

namespace ser::fuzz {

// fuzz_vm.rgen reads these enums' values as numbers.
static_assert(static_cast<uint32_t>(Getter::RayFlags) == 5 && static_cast<uint32_t>(Getter::Attributes) == 17 &&
              static_cast<uint32_t>(Getter::RecordHandle) == 19 && kGetterCount == 20);
static_assert(static_cast<uint32_t>(ReorderForm::Hint) == 0 && static_cast<uint32_t>(ReorderForm::Object) == 1 &&
              static_cast<uint32_t>(ReorderForm::ObjectHint) == 2 && static_cast<uint32_t>(ReorderForm::None) == 3 &&
              static_cast<uint32_t>(ReorderForm::Hinted) == 4);
static_assert(static_cast<uint32_t>(HintExpr::Lane) == 1 && static_cast<uint32_t>(HintExpr::PrimitiveIndex) == 2 &&
              static_cast<uint32_t>(HintExpr::LaneHash) == 3);
static_assert(static_cast<uint32_t>(Cond::Control) == 0 && static_cast<uint32_t>(Cond::LaneMod) == 1 &&
              static_cast<uint32_t>(Cond::IsHit) == 2 && static_cast<uint32_t>(Cond::IsMiss) == 3 &&
              static_cast<uint32_t>(Cond::NotEmpty) == 4 && static_cast<uint32_t>(Cond::LoopParity) == 5);

namespace {

using Instr = std::array<uint32_t, kFuzzVmWords>;

struct Encoder {
  Dialect d;
  bool raygen;
  std::vector<Instr> out;

  Instr& emit(uint32_t op, const Stmt& s) {
    Instr i{};
    i[kVmOp] = op;
    i[kVmObject] = s.object;
    i[kVmPayload] = s.payload;
    out.push_back(i);
    return out.back();
  }
  static void traceArgs(Instr& i, const Stmt& s) {
    i[kVmLiteral] = s.literal;
    i[kVmArgs + 0] = s.args.flags;
    i[kVmArgs + 1] = s.args.cullMask;
    i[kVmArgs + 2] = s.args.sbtOffset;
    i[kVmArgs + 3] = s.args.sbtStride;
    i[kVmArgs + 4] = s.args.missIndex;
    i[kVmRay] = s.ray;
  }
  static void hint(Instr& i, const Stmt& s) {
    i[kVmSelect] = static_cast<uint32_t>(s.reorder);
    i[kVmHint] = static_cast<uint32_t>(s.hint);
    i[kVmHintValue] = s.hintValue;
    i[kVmBits] = s.bits;
  }

  void block(const std::vector<Stmt>& body) {
    for (const Stmt& s : body) statement(s);
  }

  void statement(const Stmt& s) {
    const bool ext = d == Dialect::Ext, fused = ext && raygen;
    switch (s.op) {
      case Op::RecordEmpty: emit(kVmRecordEmpty, s); break;
      case Op::Trace: {
        Instr& i = emit(kVmTrace, s);
        traceArgs(i, s);
        i[kVmWord] = s.word;
        break;
      }
      case Op::RecordMiss: traceArgs(emit(kVmRecordMiss, s), s); break;
      case Op::SetIndex:
        if (ext) emit(kVmSetIndex, s)[kVmValue] = s.value;
        break;
      case Op::Get:
        if (s.getter == Getter::RayFlags && !ext) break;  // EXT only, as the compiled body
        {
          Instr& i = emit(kVmGet, s);
          i[kVmSelect] = static_cast<uint32_t>(s.getter);
          i[kVmWord] = s.word;
        }
        break;
      case Op::Reorder:
        if (raygen) hint(emit(kVmReorder, s), s);
        break;
      case Op::Execute: emit(kVmExecute, s)[kVmWord] = s.word; break;
      case Op::ReorderExecute:
        if (fused) {
          Instr& i = emit(kVmReorderExecute, s);
          hint(i, s);
          i[kVmWord] = s.word;
        } else {
          if (raygen) hint(emit(kVmReorder, s), s);
          emit(kVmExecute, s)[kVmWord] = s.word;
        }
        break;
      case Op::TraceReorderExecute:
        if (fused) {
          Instr& i = emit(kVmTraceReorderExecute, s);
          traceArgs(i, s);
          hint(i, s);
          i[kVmWord] = s.word;
        } else {
          Instr& t = emit(kVmTrace, s);
          traceArgs(t, s);
          t[kVmWord] = kVmNoWord;
          if (raygen) hint(emit(kVmReorder, s), s);
          emit(kVmExecute, s)[kVmWord] = s.word;
        }
        break;
      case Op::SetPayload: emit(kVmSetPayload, s)[kVmValue] = s.value; break;
      case Op::RecordHit:
      case Op::RecordFromQuery: {
        Instr& i = emit(s.op == Op::RecordHit ? kVmRecordHit : kVmRecordFromQuery, s);
        i[kVmRay] = s.ray;
        i[kVmValue] = s.value;
        break;
      }
      case Op::If: {
        const size_t at = out.size();
        Instr& i = emit(kVmIf, s);
        i[kVmSelect] = static_cast<uint32_t>(s.cond);
        i[kVmValue] = s.condA;
        i[kVmLiteral] = s.condB;
        block(s.body);
        size_t jump = 0;
        if (!s.orElse.empty()) {
          jump = out.size();
          emit(kVmJump, s);
        }
        out[at][kVmRay] = static_cast<uint32_t>(out.size());
        if (!s.orElse.empty()) {
          block(s.orElse);
          out[jump][kVmRay] = static_cast<uint32_t>(out.size());
        }
        break;
      }
      case Op::Loop: {
        Instr& i = emit(kVmLoop, s);
        i[kVmValue] = s.count;
        i[kVmLiteral] = s.divergentCount ? 1 : 0;
        i[kVmArgs + 0] = s.bodyRays;
        i[kVmArgs + 1] = s.bodyWords;
        i[kVmRay] = s.ray;
        i[kVmWord] = s.word;
        const uint32_t first = static_cast<uint32_t>(out.size());
        block(s.body);
        emit(kVmLoopEnd, s)[kVmRay] = first;
        break;
      }
    }
  }
};

}  // namespace

std::vector<uint32_t> encode(const Program& p, Dialect d, bool raygen) {
  Encoder e{d, raygen, {}};
  e.block(p.body);
  e.out.push_back(Instr{});  // kVmEnd
  std::vector<uint32_t> words;
  words.reserve(e.out.size() * kFuzzVmWords);
  for (const Instr& i : e.out) words.insert(words.end(), i.begin(), i.end());
  return words;
}

std::vector<Step> walkEncoded(const std::vector<uint32_t>& code, Dialect d, const std::vector<uint32_t>& control,
                              uint32_t lane, const std::function<bool(uint32_t)>& tracedIsHit) {
  enum { kEmpty, kHit, kMiss };
  std::array<int, 3> kind{kEmpty, kEmpty, kEmpty};
  std::vector<Step> steps;
  bool inLoop = false;
  uint32_t i0 = 0, count = 0, rays = 0, rayStride = 0, words = 0, wordStride = 0, pc = 0;
  const auto rayAt = [&](uint32_t rel) { return inLoop ? rays + rel + i0 * rayStride : rel; };
  const auto wordAt = [&](uint32_t rel) { return rel == kVmNoWord ? kVmNoWord : inLoop ? words + rel + i0 * wordStride : rel; };
  for (uint32_t step = 0; step < kFuzzVmMaxSteps; ++step) {
    if ((size_t(pc) + 1) * kFuzzVmWords > code.size()) throw std::logic_error("fuzz bytecode: pc beyond the code");
    const uint32_t* i = code.data() + size_t(pc) * kFuzzVmWords;
    const uint32_t op = i[kVmOp], o = i[kVmObject];
    if (op == kVmEnd) return steps;
    ++pc;
    switch (op) {
      case kVmRecordEmpty: kind[o] = kEmpty; steps.push_back({op, o, kVmNoWord, kVmNoWord}); break;
      case kVmTrace:
      case kVmTraceReorderExecute:
        kind[o] = tracedIsHit(rayAt(i[kVmRay])) ? kHit : kMiss;
        steps.push_back({op, o, rayAt(i[kVmRay]), wordAt(i[kVmWord])});
        break;
      case kVmRecordMiss: kind[o] = kMiss; steps.push_back({op, o, rayAt(i[kVmRay]), kVmNoWord}); break;
      case kVmRecordFromQuery:  // a lane without a hit records an empty object, in both dialects
        kind[o] = tracedIsHit(rayAt(i[kVmRay])) ? kHit : kEmpty;
        steps.push_back({op, o, rayAt(i[kVmRay]), kVmNoWord});
        break;
      case kVmRecordHit:
        kind[o] = tracedIsHit(rayAt(i[kVmRay])) ? kHit : d == Dialect::Ext ? kMiss : kEmpty;
        steps.push_back({op, o, rayAt(i[kVmRay]), kVmNoWord});
        break;
      case kVmGet:
      case kVmExecute:
      case kVmReorderExecute: steps.push_back({op, o, kVmNoWord, wordAt(i[kVmWord])}); break;
      case kVmSetIndex:
      case kVmReorder:
      case kVmSetPayload: steps.push_back({op, o, kVmNoWord, kVmNoWord}); break;
      case kVmIf: {
        const uint32_t a = i[kVmValue], b = i[kVmLiteral], c = i[kVmSelect];
        const bool taken = c == 0 ? control.at(a) != 0 : c == 1 ? lane % a == b : c == 2 ? kind[a] == kHit : c == 3 ? kind[a] == kMiss
                           : c == 4 ? kind[a] != kEmpty : ((i0 + lane) & 1) == a;
        if (!taken) pc = i[kVmRay];
        break;
      }
      case kVmJump: pc = i[kVmRay]; break;
      case kVmLoop:
        count = i[kVmLiteral] ? 1 + lane % i[kVmValue] : i[kVmValue];
        rays = i[kVmRay];
        rayStride = i[kVmArgs];
        words = i[kVmWord];
        wordStride = i[kVmArgs + 1];
        i0 = 0;
        inLoop = true;
        break;
      case kVmLoopEnd:
        if (++i0 < count) pc = i[kVmRay];
        else inLoop = false, i0 = 0;
        break;
      default: throw std::logic_error("fuzz bytecode: unknown opcode " + std::to_string(op));
    }
  }
  throw std::logic_error("fuzz bytecode: more than kFuzzVmMaxSteps steps");
}

}  // namespace ser::fuzz
