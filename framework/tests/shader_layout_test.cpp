// Every struct the shaders and the C++ code share, checked in the compiled SPIR-V: each member's Offset
// decoration and the struct's array stride against offsetof and sizeof of the C++ struct. The shared
// headers (shaders/*.h, cpp_glsl.h) write most of them once; this proves the two languages lay them out
// alike, and checks the mirrors that are written twice (RayInput, the sphere program's Aabb).
#include <gtest/gtest.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <spirv/unified1/spirv.hpp11>

#include "framework/capture/capture.h"
#include "framework/shader/compiler.h"
#include "framework/scene/scene.h"
#include "framework/ser/probe.h"
#include "shaders/smoke.h"

namespace ser {
namespace {

// A struct type of the module that carries Offset decorations (one used in a buffer block).
struct ReflectedStruct {
  std::vector<std::string> members;
  std::vector<uint32_t> offsets;
  uint32_t stride = 0;  // ArrayStride of an array of it (its size in scalar layout); 0 if none
};

std::string literalString(const std::vector<uint32_t>& spirv, size_t word) {
  std::string s;
  for (; word < spirv.size(); ++word)
    for (int b = 0; b < 4; ++b) {
      const char c = static_cast<char>((spirv[word] >> (8 * b)) & 0xFF);
      if (c == 0) return s;
      s += c;
    }
  return s;
}

// The decorated structs of a module by their OpName. Two decorated struct types of one name must agree.
std::map<std::string, ReflectedStruct> decoratedStructs(const std::vector<uint32_t>& spirv) {
  using spv::Op;
  std::map<uint32_t, std::string> names;
  std::map<uint32_t, std::map<uint32_t, std::string>> memberNames;
  std::map<uint32_t, std::map<uint32_t, uint32_t>> offsets;
  std::map<uint32_t, uint32_t> memberCounts, strides, arrayElement;
  for (size_t at = 5; at < spirv.size();) {
    const uint32_t count = spirv[at] >> 16;
    const Op op = static_cast<Op>(spirv[at] & 0xFFFF);
    if (count == 0) throw std::runtime_error("malformed SPIR-V");
    const uint32_t* w = &spirv[at];
    if (op == Op::OpName) names[w[1]] = literalString(spirv, at + 2);
    if (op == Op::OpMemberName) memberNames[w[1]][w[2]] = literalString(spirv, at + 3);
    if (op == Op::OpMemberDecorate && w[3] == uint32_t(spv::Decoration::Offset)) offsets[w[1]][w[2]] = w[4];
    if (op == Op::OpDecorate && w[2] == uint32_t(spv::Decoration::ArrayStride)) strides[w[1]] = w[3];
    if (op == Op::OpTypeStruct) memberCounts[w[1]] = count - 2;
    if (op == Op::OpTypeArray || op == Op::OpTypeRuntimeArray) arrayElement[w[1]] = w[2];
    at += count;
  }
  std::map<std::string, ReflectedStruct> out;
  for (const auto& [id, members] : memberCounts) {
    if (!offsets.count(id)) continue;  // a function-local or payload copy: no layout
    ReflectedStruct s;
    for (uint32_t m = 0; m < members; ++m) {
      s.members.push_back(memberNames[id][m]);
      s.offsets.push_back(offsets[id].count(m) ? offsets[id][m] : ~0u);
    }
    for (const auto& [array, element] : arrayElement)
      if (element == id && strides.count(array)) s.stride = strides[array];
    const auto [it, fresh] = out.emplace(names[id], s);
    if (!fresh && (it->second.offsets != s.offsets || (s.stride && it->second.stride && s.stride != it->second.stride)))
      throw std::runtime_error("two layouts of struct " + names[id]);
    if (!fresh && !it->second.stride) it->second.stride = s.stride;
  }
  return out;
}

// The C++ side of a shared layout: the GLSL struct's name, sizeof, and each member's GLSL name and offsetof.
struct CppMember {
  std::string name;
  size_t offset;
};
struct CppLayout {
  std::string glsl;
  size_t size;
  std::vector<CppMember> members;
};
#define SER_MEMBER(type, member) CppMember{#member, offsetof(type, member)}

// Empty when the module's struct is the C++ one member by member, else what differs.
std::string layoutDifference(const CppLayout& cpp, const std::map<std::string, ReflectedStruct>& module) {
  const auto it = module.find(cpp.glsl);
  if (it == module.end()) return "no decorated struct " + cpp.glsl + " in the module";
  const ReflectedStruct& g = it->second;
  std::string why;
  if (g.members.size() != cpp.members.size())
    why += cpp.glsl + " has " + std::to_string(g.members.size()) + " members in GLSL, " +
           std::to_string(cpp.members.size()) + " listed in C++; ";
  for (size_t m = 0; m < std::min(g.members.size(), cpp.members.size()); ++m)
    if (g.members[m] != cpp.members[m].name || g.offsets[m] != cpp.members[m].offset)
      why += "member " + std::to_string(m) + ": GLSL " + g.members[m] + " at " + std::to_string(g.offsets[m]) +
             ", C++ " + cpp.members[m].name + " at " + std::to_string(cpp.members[m].offset) + "; ";
  if (g.stride && g.stride != cpp.size)
    why += "array stride " + std::to_string(g.stride) + ", sizeof " + std::to_string(cpp.size) + "; ";
  return why;
}

const CppLayout kCaptureRecord{
    "CaptureRecord",
    sizeof(CaptureRecord),
    {SER_MEMBER(CaptureRecord, shader), SER_MEMBER(CaptureRecord, shaderRecord), SER_MEMBER(CaptureRecord, instanceId),
     SER_MEMBER(CaptureRecord, instanceCustomIndex), SER_MEMBER(CaptureRecord, geometryIndex),
     SER_MEMBER(CaptureRecord, primitiveId), SER_MEMBER(CaptureRecord, hitKind), SER_MEMBER(CaptureRecord, rayFlags),
     SER_MEMBER(CaptureRecord, tMin), SER_MEMBER(CaptureRecord, tMax), SER_MEMBER(CaptureRecord, t),
     SER_MEMBER(CaptureRecord, worldOrigin), SER_MEMBER(CaptureRecord, worldDirection),
     SER_MEMBER(CaptureRecord, objectOrigin), SER_MEMBER(CaptureRecord, objectDirection),
     SER_MEMBER(CaptureRecord, objectToWorld), SER_MEMBER(CaptureRecord, worldToObject),
     SER_MEMBER(CaptureRecord, attributes)}};

// ser::Ray is the scene's own description; shaders/ray_input.glsl mirrors it.
const CppLayout kRayInput{"RayInput",
                          sizeof(Ray),
                          {SER_MEMBER(Ray, origin), SER_MEMBER(Ray, tMin), SER_MEMBER(Ray, direction),
                           SER_MEMBER(Ray, tMax), SER_MEMBER(Ray, flags), SER_MEMBER(Ray, cullMask),
                           SER_MEMBER(Ray, sbtOffset), SER_MEMBER(Ray, sbtStride), SER_MEMBER(Ray, missIndex)}};

// ser::Aabb (min, max), as shaders/intersection_sphere.rint names it (lo, hi: min and max are GLSL functions).
const CppLayout kAabb{"Aabb", sizeof(Aabb), {{"lo", offsetof(Aabb, min)}, {"hi", offsetof(Aabb, max)}}};

const CppLayout kHitObjectRecord{
    "HitObjectRecord",
    sizeof(HitObjectRecord),
    {SER_MEMBER(HitObjectRecord, probed), SER_MEMBER(HitObjectRecord, state), SER_MEMBER(HitObjectRecord, instanceId),
     SER_MEMBER(HitObjectRecord, instanceCustomIndex), SER_MEMBER(HitObjectRecord, geometryIndex),
     SER_MEMBER(HitObjectRecord, primitiveIndex), SER_MEMBER(HitObjectRecord, hitKind),
     SER_MEMBER(HitObjectRecord, sbtRecordIndex), SER_MEMBER(HitObjectRecord, rayFlags),
     SER_MEMBER(HitObjectRecord, shaderRecordId), SER_MEMBER(HitObjectRecord, tMin), SER_MEMBER(HitObjectRecord, tMax),
     SER_MEMBER(HitObjectRecord, worldOrigin), SER_MEMBER(HitObjectRecord, worldDirection),
     SER_MEMBER(HitObjectRecord, objectOrigin), SER_MEMBER(HitObjectRecord, objectDirection),
     SER_MEMBER(HitObjectRecord, objectToWorld), SER_MEMBER(HitObjectRecord, worldToObject),
     SER_MEMBER(HitObjectRecord, attributes), SER_MEMBER(HitObjectRecord, payloadMarker),
     SER_MEMBER(HitObjectRecord, payloadTail), SER_MEMBER(HitObjectRecord, secondState),
     SER_MEMBER(HitObjectRecord, secondSbtIndex), SER_MEMBER(HitObjectRecord, livePayloads)}};

const CppLayout kHitInput{"HitInput",
                          sizeof(HitInput),
                          {SER_MEMBER(HitInput, instanceId), SER_MEMBER(HitInput, primitiveId),
                           SER_MEMBER(HitInput, geometryIndex), SER_MEMBER(HitInput, hitKind),
                           SER_MEMBER(HitInput, sbtRecordIndex), SER_MEMBER(HitInput, valid), SER_MEMBER(HitInput, t),
                           SER_MEMBER(HitInput, pad), SER_MEMBER(HitInput, attributes)}};

const CppLayout kSmokeOutput{"SmokeOutput",
                             sizeof(SmokeOutput),
                             {SER_MEMBER(SmokeOutput, hit), SER_MEMBER(SmokeOutput, t),
                              SER_MEMBER(SmokeOutput, primitiveId), SER_MEMBER(SmokeOutput, missIndex),
                              SER_MEMBER(SmokeOutput, barycentrics)}};

void expectLayouts(const ShaderModule& module, const std::vector<const CppLayout*>& layouts) {
  const auto structs = decoratedStructs(module.compile());
  for (const CppLayout* l : layouts) EXPECT_EQ(layoutDifference(*l, structs), "") << module.name();
}

TEST(ShaderLayout, CapturePipeline) {
  expectLayouts({VK_SHADER_STAGE_RAYGEN_BIT_KHR, "capture.rgen", {}}, {&kCaptureRecord, &kRayInput});
  expectLayouts({VK_SHADER_STAGE_INTERSECTION_BIT_KHR, "intersection_sphere.rint", {}}, {&kAabb});
}

TEST(ShaderLayout, ProbePipeline) {
  // The raygen probe binds every buffer: rays, executions, hit-object records, hit inputs.
  const ShaderModule raygen = probeShaders({Dialect::Ext, Construct::Trace, Stage::Raygen})[0];
  expectLayouts(raygen, {&kRayInput, &kCaptureRecord, &kHitObjectRecord, &kHitInput});
}

TEST(ShaderLayout, SmokePipeline) {
  expectLayouts({VK_SHADER_STAGE_RAYGEN_BIT_KHR, "smoke.rgen", {}}, {&kSmokeOutput, &kRayInput});
}

// The check itself: a member moved on one side, a member missing from the C++ list, a wrong size.
TEST(ShaderLayout, TheCheckSeesAMovedMember) {
  struct Pair {
    uint32_t a;
    float b;
  };
  const char* glsl =
      "#version 460\n#extension GL_EXT_scalar_block_layout : require\nlayout(local_size_x = 1) in;\n"
      "struct Pair { float b; uint a; };\n"
      "layout(set = 0, binding = 0, scalar) buffer B { Pair pairs[]; };\n"
      "void main() { pairs[0].a = 1u; }\n";
  const auto structs = decoratedStructs(compileGlsl(glsl, VK_SHADER_STAGE_COMPUTE_BIT, "pair.comp"));
  ASSERT_EQ(structs.at("Pair").members, (std::vector<std::string>{"b", "a"}));
  EXPECT_EQ(structs.at("Pair").offsets, (std::vector<uint32_t>{0, 4}));
  EXPECT_EQ(structs.at("Pair").stride, 8u);
  EXPECT_EQ(layoutDifference({"Pair", sizeof(Pair), {SER_MEMBER(Pair, a), SER_MEMBER(Pair, b)}}, structs),
            "member 0: GLSL b at 0, C++ a at 0; member 1: GLSL a at 4, C++ b at 4; ");
  EXPECT_EQ(layoutDifference({"Pair", sizeof(Pair), {{"b", offsetof(Pair, b)}, {"a", offsetof(Pair, a)}}}, structs),
            "member 0: GLSL b at 0, C++ b at 4; member 1: GLSL a at 4, C++ a at 0; ");
  EXPECT_EQ(layoutDifference({"Pair", sizeof(Pair), {{"b", 0}}}, structs),
            "Pair has 2 members in GLSL, 1 listed in C++; ");
  EXPECT_EQ(layoutDifference({"Pair", 12, {{"b", 0}, {"a", 4}}}, structs), "array stride 8, sizeof 12; ");
  EXPECT_EQ(layoutDifference({"Pair", 8, {{"b", 0}, {"a", 4}}}, structs), "");
}

}  // namespace
}  // namespace ser
