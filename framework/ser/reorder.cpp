#include "framework/ser/reorder.h"

#include <bit>
#include <cstring>
#include <memory>

#include "framework/engine/ray_dispatch.h"

namespace ser {

const char* shapeName(ReorderShape s) {
  switch (s) {
    case ReorderShape::Hint: return "hint";
    case ReorderShape::Loop: return "loop";
    case ReorderShape::Divergent: return "divergent_branch";
    case ReorderShape::Repeated: return "repeated";
  }
  return "?";
}

const char* hintName(HintKind h) {
  switch (h) {
    case HintKind::Zero: return "zero";
    case HintKind::AllOnes: return "all_ones";
    case HintKind::AboveBits: return "above_bits";
    case HintKind::Uniform: return "uniform";
    case HintKind::PerLane: return "per_lane";
  }
  return "?";
}

std::string ReorderKey::name() const {
  return std::string(dialectName(dialect)) + ".reorder." + shapeName(shape) + (wide ? ".wide" : "") +
         (launch != kReorderLaunch ? "." + std::to_string(launch) : "");
}

namespace {

std::string reorderCode(ReorderShape s) {
  switch (s) {
    case ReorderShape::Hint: return "reorderThread(hintFor(i), bits);\n  reorders = 1u;";
    case ReorderShape::Loop:
      return "for (uint k = 0u; k <= i % 3u; ++k) {\n    reorderThread(pcgHash(i + k), 4u);\n    reorders += 1u;\n  }";
    case ReorderShape::Divergent:
      return "if ((i & 1u) == 0u) {\n    reorderThread(pcgHash(i), 8u);\n    reorders = 1u;\n  }";
    case ReorderShape::Repeated:
      return "reorderThread(pcgHash(i), 3u);\n  reorderThread(pcgHash(i + 1u), 16u);\n  reorderThread(0u, 0u);\n"
             "  reorders = 3u;";
  }
  return "";
}

}  // namespace

ShaderModule reorderShader(const ReorderKey& key) {
  Substitutions s = {{"DIALECT", key.dialect == Dialect::Ext ? "EXT" : "NV"},
                     {"REORDER", reorderCode(key.shape)},
                     {"WIDE_EXTENSIONS", ""},
                     {"WIDE_MAKE", ""},
                     {"WIDE_WRITE", ""}};
  if (key.wide) {
    s["WIDE_EXTENSIONS"] = "#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require";
    s["WIDE_MAKE"] =
        "const uint64_t v64 = (uint64_t(seed(i, 35u)) << 32) | uint64_t(seed(i, 36u));\n"
        "  const double vd = packDouble2x32(uvec2(seed(i, 37u), (seed(i, 38u) & 0x800FFFFFu) | 0x3FE00000u));";
    s["WIDE_WRITE"] =
        "words[o + 35u] = uint(v64); words[o + 36u] = uint(v64 >> 32); "
        "words[o + 37u] = unpackDouble2x32(vd).x; words[o + 38u] = unpackDouble2x32(vd).y;";
  }
  return {VK_SHADER_STAGE_RAYGEN_BIT_KHR, "ser_reorder.rgen", s};
}

namespace {

FeatureSet reorderFeatures(const ReorderKey& key) {
  FeatureSet f{Feature::RayTracingPipeline, dialectFeature(key.dialect)};
  if (key.wide) f.add(Feature::ShaderInt64).add(Feature::ShaderFloat64);
  return f;
}

}  // namespace

ReorderResult runReorder(Session& session, const ReorderKey& key, HintKind hint, uint32_t bits) {
  // Bindings: 0 kReorderWords words per invocation, 1 control (bits, hint kind, the side-effect counter).
  RayDispatch d;
  d.features = reorderFeatures(key);
  d.program.raygen = reorderShader(key);
  const uint32_t control[4] = {bits, static_cast<uint32_t>(hint), 0, 0};
  BufferSpec controlBuffer = BufferSpec::input(1, std::span<const uint32_t>(control));
  controlBuffer.readBack = true;
  d.buffers = {BufferSpec::output(0, sizeof(uint32_t) * kReorderWords * key.launch), controlBuffer};
  d.sbt = SbtDesc{{0, {}}, {}, {}, {}};
  d.launch.width = key.launch;
  const DispatchOutputs& out = dispatch(session, d);
  return {out.read<uint32_t>(0, size_t(kReorderWords) * key.launch), out.read<uint32_t>(1, 4)[2], key.launch};
}

namespace {

uint32_t seed(uint32_t i, uint32_t k) { return pcgHash(i * 64u + k); }  // ser_reorder.rgen's pcg
uint32_t fbits(uint32_t x) { return (x & 0x807FFFFFu) | 0x3F000000u; }

}  // namespace

uint32_t expectedStateWord(uint32_t i, uint32_t k, uint32_t launchSize) {
  switch (k) {
    case 0: return seed(i, 0) & 1u;
    case 1: case 2: return seed(i, k);
    case 27: return seed(i, 40u + (i * 3u) % 8u);
    case 28: return seed(i, 40u + (i * 5u + 1u) % 8u);
    case 29: return seed(i, 29);
    case 33: return i;
    case 34: return launchSize;
    case 35: case 36: return seed(i, k == 35 ? 36 : 35);  // low word first: v64 = seed35 << 32 | seed36
    case 37: return seed(i, 37);
    case 38: return (seed(i, 38) & 0x800FFFFFu) | 0x3FE00000u;
    default: break;
  }
  if (k >= 8 && k <= 10) return seed(i, k);        // ivec3
  return fbits(seed(i, k));                        // floats: 3, 4..7, 11..26, 30..32
}

uint32_t expectedReorders(ReorderShape shape, uint32_t i) {
  switch (shape) {
    case ReorderShape::Hint: return 1;
    case ReorderShape::Loop: return i % 3 + 1;
    case ReorderShape::Divergent: return (i & 1) == 0 ? 1 : 0;
    case ReorderShape::Repeated: return 3;
  }
  return 0;
}

}  // namespace ser
