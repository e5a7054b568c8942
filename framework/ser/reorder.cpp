#include "framework/ser/reorder.h"

#include <bit>
#include <cstring>
#include <memory>

#include "framework/core/session.h"
#include "framework/vk/buffer.h"
#include "framework/vk/descriptors.h"
#include "framework/vk/rt_pipeline.h"
#include "framework/vk/sbt.h"
#include "framework/vk/shader_program.h"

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

ProbeShader reorderShader(const ReorderKey& key) {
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

struct ReorderPipeline {
  std::shared_ptr<const DescriptorLayout> layout;
  std::unique_ptr<RtPipeline> pipeline;
};

FeatureSet reorderFeatures(const ReorderKey& key) {
  FeatureSet f{Feature::RayTracingPipeline, dialectFeature(key.dialect)};
  if (key.wide) f.add(Feature::ShaderInt64).add(Feature::ShaderFloat64);
  return f;
}

}  // namespace

const ReorderResult& runReorder(Session& session, const ReorderKey& key, HintKind hint, uint32_t bits) {
  const std::string id = "reorder.result." + key.name() + "." + hintName(hint) + "." + std::to_string(bits);
  return session.shared<ReorderResult>(id, [&] {
    Device& device = session.device(reorderFeatures(key));
    Buffer words(device, sizeof(uint32_t) * kReorderWords * key.launch, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    words.fill(0);
    const uint32_t control[4] = {bits, static_cast<uint32_t>(hint), 0, 0};
    Buffer controlBuffer = makeBuffer(device, std::span<const uint32_t>(control), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    const Bindings bindings = Bindings().storageBuffer(0, words).storageBuffer(1, controlBuffer);
    auto& shared = session.shared<ReorderPipeline>("reorder.pipeline." + key.name(), [&] {
      auto p = std::make_unique<ReorderPipeline>();
      p->layout = std::make_shared<DescriptorLayout>(device, bindings);
      const ProbeShader shader = reorderShader(key);
      RtPipelineDesc desc;
      desc.raygen.push_back(addShader(desc, shader.stage, shader.file, shader.subs));
      p->pipeline = std::make_unique<RtPipeline>(device, desc, p->layout->pipelineLayout());
      return p;
    });
    DescriptorSet set(device, shared.layout, bindings);
    Sbt sbt(device, *shared.pipeline, SbtDesc{{0, {}}, {}, {}, {}});
    device.submit([&](VkCommandBuffer cmd) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, shared.pipeline->handle());
      set.bind(cmd);
      traceRays(cmd, sbt, key.launch);
    });
    auto r = std::make_unique<ReorderResult>();
    r->words = words.read<uint32_t>();
    r->counter = controlBuffer.read<uint32_t>()[2];
    r->launch = key.launch;
    return r;
  });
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
