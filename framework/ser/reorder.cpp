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

ShaderModule reorderShader(const ReorderKey& key) {
  // The shape is chosen by name in the shader (SHAPE_<name>).
  return {VK_SHADER_STAGE_RAYGEN_BIT_KHR, "ser_reorder.rgen",
          {{"DIALECT", key.dialect == Dialect::Ext ? "EXT" : "NV"}, {"SHAPE", shapeName(key.shape)},
           {"WIDE", key.wide ? "1" : "0"}}};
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

uint32_t expectedStateWord(uint32_t i, uint32_t k, uint32_t launchSize) {
  switch (k) {
    case kWordBool: return stateSeed(i, k) & 1u;
    case kWordInt: case kWordUint: return stateSeed(i, k);
    case kWordArray: return stateSeed(i, kArraySeeds + (i * 3u) % 8u);
    case kWordArray + 1: return stateSeed(i, kArraySeeds + (i * 5u + 1u) % 8u);
    case kWordStruct: return stateSeed(i, k);
    case kWordLaunch: return i;
    case kWordLaunch + 1: return launchSize;
    // Low word first: the int64 is stateSeed(kWordInt64) << 32 | stateSeed(kWordInt64 + 1).
    case kWordInt64: return stateSeed(i, kWordInt64 + 1);
    case kWordInt64 + 1: return stateSeed(i, kWordInt64);
    case kWordFloat64: return stateSeed(i, k);
    case kWordFloat64 + 1: return finiteDoubleHighBits(stateSeed(i, k));
    default: break;
  }
  if (k >= kWordIvec3 && k < kWordIvec3 + 3) return stateSeed(i, k);
  return finiteFloatBits(stateSeed(i, k));  // the float, vec4, mat4 and the struct's float and vec2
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
