#include "framework/fuzz/coverage.h"

#include <cstdio>
#include <functional>
#include <sstream>

#define SPV_ENABLE_UTILITY_CODE  // spv::OpToString
#include <spirv/unified1/spirv.hpp>

#include "framework/scene/scene.h"
#include "shaders/fuzz.h"

namespace ser::fuzz {

namespace {

std::string hex(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%Xu", v);
  return b;
}

const char* getterInstruction(Getter g) {
  switch (g) {
    case Getter::IsHit: return "OpHitObjectIsHit";
    case Getter::IsMiss: return "OpHitObjectIsMiss";
    case Getter::IsEmpty: return "OpHitObjectIsEmpty";
    case Getter::RayTMin: return "OpHitObjectGetRayTMin";
    case Getter::RayTMax: return "OpHitObjectGetRayTMax";
    case Getter::RayFlags: return "OpHitObjectGetRayFlags";
    case Getter::WorldOrigin: return "OpHitObjectGetWorldRayOrigin";
    case Getter::WorldDirection: return "OpHitObjectGetWorldRayDirection";
    case Getter::ObjectOrigin: return "OpHitObjectGetObjectRayOrigin";
    case Getter::ObjectDirection: return "OpHitObjectGetObjectRayDirection";
    case Getter::ObjectToWorld: return "OpHitObjectGetObjectToWorld";
    case Getter::WorldToObject: return "OpHitObjectGetWorldToObject";
    case Getter::CustomIndex: return "OpHitObjectGetInstanceCustomIndex";
    case Getter::InstanceId: return "OpHitObjectGetInstanceId";
    case Getter::GeometryIndex: return "OpHitObjectGetGeometryIndex";
    case Getter::PrimitiveIndex: return "OpHitObjectGetPrimitiveIndex";
    case Getter::HitKind: return "OpHitObjectGetHitKind";
    case Getter::Attributes: return "OpHitObjectGetAttributes";
    case Getter::SbtIndex: return "OpHitObjectGetShaderBindingTableRecordIndex";
    case Getter::RecordHandle: return "OpHitObjectGetShaderRecordBufferHandle";
  }
  return "";
}

}  // namespace

void countCoverage(const Program& p, Dialect d, std::map<std::string, uint64_t>& c) {
  const bool ext = d == Dialect::Ext;
  const std::string suffix = ext ? "EXT" : "NV";
  const auto instr = [&](const std::string& name) { c["instruction." + name + suffix]++; };
  static const char* ops[] = {"record_empty", "trace", "record_miss", "set_index", "get", "reorder", "execute",
                              "reorder_execute", "trace_reorder_execute", "set_payload", "if", "loop", "record_hit",
                              "record_from_query"};
  const auto reorderThread = [&](ReorderForm f) { instr(f == ReorderForm::Hint ? "OpReorderThreadWithHint" : "OpReorderThreadWithHitObject"); };
  std::function<void(const std::vector<Stmt>&)> walk = [&](const std::vector<Stmt>& body) {
    for (const Stmt& s : body) {
      if (s.op == Op::SetIndex && !ext) continue;
      c[std::string("op.") + ops[static_cast<int>(s.op)]]++;
      switch (s.op) {
        case Op::RecordEmpty: instr("OpHitObjectRecordEmpty"); break;
        case Op::Trace: instr("OpHitObjectTraceRay"); break;
        case Op::RecordMiss: instr("OpHitObjectRecordMiss"); break;
        case Op::SetIndex:
          instr("OpHitObjectIsEmpty");
          instr("OpHitObjectGetShaderBindingTableRecordIndex");
          instr("OpHitObjectSetShaderBindingTableRecordIndex");
          break;
        case Op::Get:
          if (s.getter == Getter::RayFlags && !ext) break;
          c[std::string("getter.") + getterName(s.getter)]++;
          instr(getterInstruction(s.getter));
          if (s.getter == Getter::Attributes) instr("OpHitObjectGetHitKind");
          if (s.getter == Getter::RecordHandle) instr("OpHitObjectIsEmpty");
          break;
        case Op::Reorder:
          reorderThread(s.reorder);
          if (s.hint == HintExpr::PrimitiveIndex && s.reorder != ReorderForm::Object) instr("OpHitObjectGetPrimitiveIndex");
          break;
        case Op::Execute: instr("OpHitObjectExecuteShader"); break;
        case Op::ReorderExecute:
          if (ext) instr("OpHitObjectReorderExecuteShader");
          else {
            reorderThread(s.reorder);
            instr("OpHitObjectExecuteShader");
          }
          break;
        case Op::TraceReorderExecute:
          if (ext) instr("OpHitObjectTraceReorderExecute");
          else {
            instr("OpHitObjectTraceRay");
            reorderThread(s.reorder);
            instr("OpHitObjectExecuteShader");
          }
          break;
        case Op::RecordHit:
          if (ext) {
            instr("OpHitObjectTraceRay");
            if (s.value) {
              instr("OpHitObjectIsEmpty");
              instr("OpHitObjectGetShaderBindingTableRecordIndex");
              instr("OpHitObjectSetShaderBindingTableRecordIndex");
            }
          } else {
            instr(s.value ? "OpHitObjectRecordHitWithIndex" : "OpHitObjectRecordHit");
            instr("OpHitObjectRecordEmpty");  // lanes with no hit to record
          }
          break;
        case Op::RecordFromQuery:
          instr(ext ? "OpHitObjectRecordFromQuery" : "OpHitObjectTraceRay");
          instr("OpHitObjectRecordEmpty");  // lanes with no hit to record
          break;
        case Op::If:
          if (s.cond == Cond::IsHit) instr("OpHitObjectIsHit");
          if (s.cond == Cond::IsMiss) instr("OpHitObjectIsMiss");
          if (s.cond == Cond::NotEmpty) instr("OpHitObjectIsEmpty");
          break;
        default: break;
      }
      if (s.op == Op::Reorder || ((s.op == Op::ReorderExecute || s.op == Op::TraceReorderExecute) && s.reorder == ReorderForm::Hinted)) {
        if (s.reorder != ReorderForm::Object) c["reorder.bits_" + std::to_string(s.bits)]++;
        static const char* forms[] = {"hint", "object", "object_hint", "none", "hinted"};
        c[std::string("reorder.form.") + forms[static_cast<int>(s.reorder)]]++;
      }
      if (s.op == Op::If) {
        static const char* conds[] = {"control", "lane_mod", "is_hit", "is_miss", "not_empty", "loop_parity"};
        c[std::string("if.") + conds[static_cast<int>(s.cond)]]++;
      }
      if (s.op == Op::Loop) c[s.divergentCount ? "loop.divergent_count" : "loop.uniform_count"]++;
      walk(s.body);
      walk(s.orElse);
    }
  };
  walk(p.body);
  forEachRay(p.body, 0, 0, 1, [&](const Stmt& s, uint32_t slot) {
    for (uint32_t lane = 0; lane < kFuzzLanes; ++lane) {
      const Ray& r = p.rays[size_t(lane) * p.raysPerLane + slot];
      for (uint32_t bit = 1; bit <= kRaySkipAabbs; bit <<= 1)
        if (r.flags & bit) c["flag." + hex(bit)]++;
      if (s.op != Op::RecordMiss) c[(r.sbtOffset & 0xF) || (r.sbtStride & 0xF) != 1 ? "trace.sbt_offset_or_stride" : "trace.sbt_default"]++;
    }
  });
}

std::vector<std::string> serInstructions(Dialect d) {
  const std::string suffix = d == Dialect::Ext ? "EXT" : "NV";
  std::vector<std::string> out;
  for (uint32_t op = 0; op < 0x10000; ++op) {
    const char* name = spv::OpToString(static_cast<spv::Op>(op));
    if (std::string_view(name) == "Unknown") continue;
    const std::string n = name;
    if ((n.rfind("OpHitObject", 0) == 0 || n.rfind("OpReorderThread", 0) == 0) && n.size() > suffix.size() &&
        n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(n);
  }
  return out;
}

const std::map<std::string, std::string>& notGenerated(Dialect d) {
  static const std::string motion = "motion: no device here has VK_NV_ray_tracing_motion_blur (ser.<d>.motion.* cover it)";
  static const std::map<std::string, std::string> ext = {
      {"OpHitObjectGetIntersectionTriangleVertexPositionsEXT", "position fetch: ser.ext.triangle_vertex_positions* cover it"},
      {"OpHitObjectGetCurrentTimeEXT", motion},
      {"OpHitObjectRecordMissMotionEXT", motion},
      {"OpHitObjectTraceRayMotionEXT", motion},
      {"OpHitObjectTraceMotionReorderExecuteEXT", motion},
  };
  static const std::map<std::string, std::string> nv = {
      {"OpHitObjectGetCurrentTimeNV", motion},
      {"OpHitObjectRecordMissMotionNV", motion},
      {"OpHitObjectTraceRayMotionNV", motion},
      {"OpHitObjectRecordHitMotionNV", motion},
      {"OpHitObjectRecordHitWithIndexMotionNV", motion},
      {"OpHitObjectGetClusterIdNV", "SPV_NV_cluster_acceleration_structure, not SER"},
      {"OpHitObjectGetSpherePositionNV", "SPV_NV_linear_swept_spheres, not SER"},
      {"OpHitObjectGetSphereRadiusNV", "SPV_NV_linear_swept_spheres, not SER"},
      {"OpHitObjectGetLSSPositionsNV", "SPV_NV_linear_swept_spheres, not SER"},
      {"OpHitObjectGetLSSRadiiNV", "SPV_NV_linear_swept_spheres, not SER"},
      {"OpHitObjectIsSphereHitNV", "SPV_NV_linear_swept_spheres, not SER"},
      {"OpHitObjectIsLSSHitNV", "SPV_NV_linear_swept_spheres, not SER"},
  };
  return d == Dialect::Ext ? ext : nv;
}

std::string coverageReport(uint64_t first, uint64_t count) {
  std::map<std::string, uint64_t> c;
  for (uint64_t seed = first; seed < first + count; ++seed) {
    const Program p = generate(seed);
    for (Dialect d : {Dialect::Ext, Dialect::Nv}) countCoverage(p, d, c);
  }
  std::ostringstream out;
  out << "coverage of seeds " << first << ".." << first + count - 1 << " (both dialects; static counts, rays per lane)\n";
  for (const auto& [k, v] : c)
    if (k.rfind("instruction.", 0) != 0) out << "  " << k << " " << v << "\n";
  for (Dialect d : {Dialect::Ext, Dialect::Nv}) {
    const std::vector<std::string> all = serInstructions(d);
    size_t made = 0;
    for (const std::string& i : all) made += c.count("instruction." + i) > 0;
    out << dialectName(d) << " SER instructions: " << made << " of " << all.size() << " generated\n";
    for (const std::string& i : all) {
      auto it = c.find("instruction." + i);
      if (it != c.end()) out << "  " << i << " " << it->second << "\n";
      else {
        auto why = notGenerated(d).find(i);
        out << "  " << i << " never" << (why != notGenerated(d).end() ? " (" + why->second + ")" : std::string(" (unexplained)")) << "\n";
      }
    }
  }
  return out.str();
}

}  // namespace ser::fuzz
