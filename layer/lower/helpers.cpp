// The helper functions the lowering adds to a module (DESIGN.md "How each operation is lowered"). They may
// hold any structured control flow; the application's functions only call them.
#include <algorithm>

#include <spirv/unified1/GLSL.std.450.h>
#include <spirv/unified1/spirv.hpp11>

#include "layer/lower/context.h"
#include "layer/lower/serialize.h"

namespace serlayer::lower {

using spv::Op;

namespace {
const std::string kWhat = "HitObjectValue";
}

uint32_t Ctx::insert(Emitter& e, uint32_t object, uint32_t member, uint32_t value) {
  return e.op(uint32_t(Op::OpCompositeInsert), ho(), {value, object, member});
}

uint32_t Ctx::makeObject(Emitter& e, const std::map<uint32_t, uint32_t>& members) {
  std::vector<uint32_t> parts;
  for (uint32_t i = 0; i < kMemberCount; ++i) {
    auto it = members.find(i);
    parts.push_back(it != members.end() ? it->second : b.cNull(memberType(i)));
  }
  return e.construct(ho(), parts);
}

// Only the members the pipeline reads move through the slot (fields.cpp); the others stay zero, unread.
uint32_t Ctx::fnStoreObject(uint32_t members) {
  return helper("store_object_" + std::to_string(members), [&] {
    FunctionBuilder f(b, b.tVoid(), {ho()}, "ser_store_object");
    Emitter& e = f.e();
    const SlotAccess s = slot(e);
    for (uint32_t m = 0; m < kMemberCount; ++m) {
      if (!needs(m) || !((members >> m) & 1u)) continue;
      const auto words = serialize(e, e.extract(memberType(m), f.param(0), {m}), memberType(m), kWhat);
      const uint32_t at = wordOf(m);
      for (uint32_t i = 0; i < words.size(); ++i) slotStore(e, s, at + i, words[i]);
    }
    f.ret();
    f.finish();
    return f.id();
  });
}

uint32_t Ctx::fnLoadObject() {
  return helper("load_object", [&] {
    FunctionBuilder f(b, ho(), {}, "ser_load_object");
    Emitter& e = f.e();
    const SlotAccess s = slot(e);
    std::vector<uint32_t> parts;
    for (uint32_t m = 0; m < kMemberCount; ++m) {
      if (!needs(m)) {
        parts.push_back(b.cNull(memberType(m)));
        continue;
      }
      const uint32_t at = wordOf(m), n = wordCount(b, memberType(m), kWhat);
      std::vector<uint32_t> words;
      for (uint32_t i = 0; i < n; ++i) words.push_back(slotLoad(e, s, at + i));
      size_t pos = 0;
      parts.push_back(deserialize(e, words, pos, memberType(m), kWhat));
    }
    f.ret(e.construct(ho(), parts));
    f.finish();
    return f.id();
  });
}

uint32_t Ctx::fnSetMode() {
  return helper("set_mode", [&] {
    FunctionBuilder f(b, b.tVoid(), {u32()}, "ser_set_mode");
    Emitter& e = f.e();
    const SlotAccess s = slot(e);
    slotStore(e, s, kModeWord, f.param(0));
    f.ret();
    f.finish();
    return f.id();
  });
}

uint32_t Ctx::fnModeNone() {
  return helper("mode_none", [&] {
    FunctionBuilder f(b, b.tVoid(), {}, "ser_mode_none");
    f.e().call(b.tVoid(), fnSetMode(), {cu(kModeNone)});
    f.ret();
    f.finish();
    return f.id();
  });
}

uint32_t Ctx::fnGetMode() {
  return helper("get_mode", [&] {
    FunctionBuilder f(b, u32(), {}, "ser_get_mode");
    Emitter& e = f.e();
    const SlotAccess s = slot(e);
    f.ret(slotLoad(e, s, kModeWord));
    f.finish();
    return f.id();
  });
}

uint32_t Ctx::fnBeginCapture() {
  return helper("begin_capture", [&] {
    FunctionBuilder f(b, b.tVoid(), {u32(), u32(), u32()}, "ser_begin_capture");
    Emitter& e = f.e();
    const SlotAccess s = slot(e);
    // Mode CAPTURE, or FAST with whether the closest-hit then runs the application's body.
    slotStore(e, s, kModeWord, f.param(1));
    slotStore(e, s, kFastRunWord, f.param(2));
    // A miss shader (or no shader at all: a null miss record) leaves this kind.
    slotStore(e, s, kKindWord, cu(kKindMiss));
    // The application's ray flags, for the any-hit and intersection shaders of the capture trace, which
    // traces with SkipClosestHitShader cleared (prologues.cpp, virtualizeIncomingFlags).
    slotStore(e, s, kFlagsWord, f.param(0));
    f.ret();
    f.finish();
    return f.id();
  });
}

uint32_t Ctx::fnEndCapture() {
  return helper("end_capture", [&] {
    const uint32_t u = u32(), f32t = f32(), v3 = vec3();
    FunctionBuilder f(b, ho(), {u, u, u, u, u, v3, f32t, v3, f32t, u}, "ser_end_capture");
    Emitter& e = f.e();
    const uint32_t flags = f.param(0), cull = f.param(1), off = f.param(2), stride = f.param(3), miss = f.param(4),
                   origin = f.param(5), tMin = f.param(6), dir = f.param(7), tMax = f.param(8), entry = f.param(9);
    const uint32_t result = f.localVar(ho());
    const SlotAccess s = slot(e);
    const uint32_t kind = slotLoad(e, s, kKindWord);
    // Whatever ran (or nothing, for a null record), the capture is over.
    slotStore(e, s, kModeWord, cu(kModeNone));
    f.ifThen(
        e.ieq(kind, cu(kKindHit)),
        [&] {
          uint32_t obj = e.call(ho(), fnLoadObject(), {});
          obj = insert(e, obj, kMFlags, flags);
          obj = insert(e, obj, kMCull, cull);
          obj = insert(e, obj, kMTMin, tMin);
          obj = insert(e, obj, kMWorldOrigin, origin);
          obj = insert(e, obj, kMWorldDir, dir);
          if (!needs(kMSbt)) {
            e.store(result, obj);
            return;
          }
          const uint32_t geom = e.extract(u, obj, {kMGeometry}), inst = e.extract(u, obj, {kMInstanceId});
          // An instance the layer has no copy of (an address no TLAS matched) reads as SBT offset 0, not
          // outside the copies.
          const uint32_t offVar = f.localVar(u);
          e.store(offVar, cu(0));
          f.ifThen(e.call(b.tBool(), fnInstanceValid(), {entry, inst}),
                   [&] { e.store(offVar, instanceWord(e, s.info, entry, inst, di::kInstanceSbtOffset)); });
          // Vulkan "Shader Binding Table" hit-group indexing:
          // instance offset + (offset & 0xF) + (stride & 0xF) * geometry.
          const uint32_t instOff = e.band(e.load(u, offVar), cu(0xFFFFFF));
          const uint32_t index = e.iadd(e.iadd(instOff, e.band(off, cu(0xF))), e.imul(e.band(stride, cu(0xF)), geom));
          e.store(result, insert(e, obj, kMSbt, index));
        },
        [&] {
          e.store(result, makeObject(e, {{kMKind, cu(kKindMiss)}, {kMFlags, flags}, {kMCull, cull},
                                         {kMSbt, e.band(miss, cu(0xFFFF))}, {kMTMin, tMin}, {kMTMax, tMax},
                                         {kMWorldOrigin, origin}, {kMWorldDir, dir}}));
        });
    f.ret(e.load(ho(), result));
    f.finish();
    return f.id();
  });
}

uint32_t Ctx::fnRecordHit() {
  return helper("record_hit", [&] {
    const uint32_t u = u32(), f32t = f32(), v3 = vec3(), bl = b.tBool();
    FunctionBuilder f(b, ho(), {u, u, u, u, u, u, u, u, bl, v3, f32t, v3, f32t, attrArray()}, "ser_record_hit");
    Emitter& e = f.e();
    const uint32_t entry = f.param(0), inst = f.param(1), prim = f.param(2), geom = f.param(3), hk = f.param(4),
                   given = f.param(5), off = f.param(6), stride = f.param(7), useGiven = f.param(8),
                   origin = f.param(9), tMin = f.param(10), dir = f.param(11), tMax = f.param(12),
                   attrs = f.param(13);
    const uint32_t result = f.localVar(ho());
    // An instance the layer cannot read (no TLAS matched the address, or an index past the instance count,
    // which the specification leaves undefined) records an empty object rather than reading outside the copy.
    e.store(result, b.cNull(ho()));
    f.ifThen(e.call(b.tBool(), fnInstanceValid(), {entry, inst}), [&] {
      const uint32_t info = dispatchInfo(e);
      // VkTransformMatrixKHR: 3 rows of 4 floats, row-major.
      uint32_t m[3][4];
      for (uint32_t r = 0; r < 3; ++r)
        for (uint32_t c = 0; c < 4; ++c) m[r][c] = e.bitcast(f32t, instanceWord(e, info, entry, inst, 4 * r + c));
      const uint32_t custom = e.band(instanceWord(e, info, entry, inst, di::kInstanceCustomIndex), cu(0xFFFFFF));
      const uint32_t instOff = e.band(instanceWord(e, info, entry, inst, di::kInstanceSbtOffset), cu(0xFFFFFF));
      const uint32_t computed = e.iadd(e.iadd(instOff, e.band(off, cu(0xF))), e.imul(e.band(stride, cu(0xF)), geom));
      const uint32_t index = e.select(u, useGiven, given, computed);
      std::vector<uint32_t> cols;
      for (uint32_t c = 0; c < 4; ++c) cols.push_back(e.construct(v3, {m[0][c], m[1][c], m[2][c]}));
      const uint32_t o2w = e.construct(mat43(), cols);
      const uint32_t mat3 = b.tMat(v3, 3);
      const uint32_t inv = e.glsl(mat3, GLSLstd450MatrixInverse, {e.construct(mat3, {cols[0], cols[1], cols[2]})});
      auto mul = [&](uint32_t v) { return e.op(uint32_t(Op::OpMatrixTimesVector), v3, {inv, v}); };
      // The affine inverse: [A^-1 | -A^-1 t].
      const uint32_t t = e.op(uint32_t(Op::OpFNegate), v3, {mul(cols[3])});
      const uint32_t w2o = e.construct(mat43(), {e.extract(v3, inv, {0}), e.extract(v3, inv, {1}),
                                                 e.extract(v3, inv, {2}), t});
      const uint32_t objOrigin = e.op(uint32_t(Op::OpFAdd), v3, {mul(origin), t});
      e.store(result, makeObject(e, {{kMKind, cu(kKindHit)}, {kMSbt, index}, {kMTMin, tMin}, {kMTMax, tMax},
                                     {kMHitKind, hk}, {kMCustomIndex, custom}, {kMInstanceId, inst},
                                     {kMGeometry, geom}, {kMPrimitive, prim}, {kMWorldOrigin, origin},
                                     {kMWorldDir, dir}, {kMObjectOrigin, objOrigin}, {kMObjectDir, mul(dir)},
                                     {kMObjectToWorld, o2w}, {kMWorldToObject, w2o}, {kMAttributes, attrs}}));
    });
    f.ret(e.load(ho(), result));
    f.finish();
    return f.id();
  });
}

uint32_t Ctx::fnFindAs() {
  return helper("find_as", [&] {
    const uint32_t u = u32();
    FunctionBuilder f(b, u, {uvec2()}, "ser_find_as");
    Emitter& e = f.e();
    const uint32_t result = f.localVar(u), i = f.localVar(u);
    const uint32_t info = dispatchInfo(e), table = entryTable(e, info);
    const uint32_t first = cu(plan.entries()), end = e.iadd(first, infoWord(e, info, di::kTlasListCount));
    const uint32_t lo = e.extract(u, f.param(0), {0}), hi = e.extract(u, f.param(0), {1});
    e.store(result, cu(0xFFFFFFFFu));  // not found: ser_instance_valid rejects it, so nothing reads the entry
    e.store(i, first);
    f.loop([&] { return e.ult(e.load(u, i), end); },
           [&] {
             const uint32_t entry = e.load(u, i);
             const uint32_t match = e.op(uint32_t(Op::OpLogicalAnd), b.tBool(),
                                         {e.ieq(entryWord(e, table, entry, di::kEntryAddress), lo), e.ieq(entryWord(e, table, entry, di::kEntryAddress + 1), hi)});
             f.ifThen(match, [&] { e.store(result, e.load(u, i)); });
             e.store(i, e.iadd(e.load(u, i), cu(1)));
           });
    f.ret(e.load(u, result));
    f.finish();
    return f.id();
  });
}

uint32_t Ctx::fnInstanceValid() {
  return helper("instance_valid", [&] {
    const uint32_t u = u32(), bl = b.tBool();
    FunctionBuilder f(b, bl, {u, u}, "ser_instance_valid");
    Emitter& e = f.e();
    const uint32_t entry = f.param(0), instance = f.param(1);
    const uint32_t result = f.localVar(bl);
    e.store(result, b.cBool(false));
    const uint32_t info = dispatchInfo(e);
    // Entries past the descriptor entries exist only as the TLAS list (word 16 counts them); ser_find_as gives
    // 0xFFFFFFFF for an address no TLAS matched.
    const uint32_t limit = plan.needsList ? e.iadd(cu(plan.entries()), infoWord(e, info, di::kTlasListCount)) : cu(plan.entries());
    f.ifThen(e.ult(entry, limit), [&] {
      const uint32_t table = entryTable(e, info);
      const uint32_t count = entryWord(e, table, entry, di::kEntryInstanceCount);
      const uint32_t lo = entryWord(e, table, entry, di::kEntryInstances), hi = entryWord(e, table, entry, di::kEntryInstances + 1);
      const uint32_t hasCopy =
          e.op(uint32_t(Op::OpINotEqual), bl, {e.op(uint32_t(Op::OpBitwiseOr), u, {lo, hi}), cu(0)});
      e.store(result, e.op(uint32_t(Op::OpLogicalAnd), bl, {e.ult(instance, count), hasCopy}));
    });
    f.ret(e.load(bl, result));
    f.finish();
    return f.id();
  });
}

uint32_t Ctx::fnRecordBufferHandle() {
  return helper("record_buffer_handle", [&] {
    const uint32_t u = u32();
    FunctionBuilder f(b, uvec2(), {ho()}, "ser_shader_record_handle");
    Emitter& e = f.e();
    const uint32_t obj = f.param(0), info = dispatchInfo(e);
    const uint32_t kind = e.extract(u, obj, {kMKind}), index = e.extract(u, obj, {kMSbt});
    const uint32_t isHit = e.ieq(kind, cu(kKindHit));
    const uint32_t baseLo = e.select(u, isHit, infoWord(e, info, di::kHitBase), infoWord(e, info, di::kMissBase));
    const uint32_t baseHi = e.select(u, isHit, infoWord(e, info, di::kHitBase + 1), infoWord(e, info, di::kMissBase + 1));
    const uint32_t stride = e.select(u, isHit, infoWord(e, info, di::kHitStride), infoWord(e, info, di::kMissStride));
    // base + index * stride + handleSize in 64 bits, from 32-bit halves (no Int64).
    const uint32_t pair = b.tStructFresh({u, u});
    const uint32_t prod = e.op(uint32_t(Op::OpUMulExtended), pair, {index, stride});
    const uint32_t sum1 = e.op(uint32_t(Op::OpIAddCarry), pair, {e.extract(u, prod, {0}), infoWord(e, info, di::kHandleSize)});
    const uint32_t hi1 = e.iadd(e.extract(u, prod, {1}), e.extract(u, sum1, {1}));
    const uint32_t sum2 = e.op(uint32_t(Op::OpIAddCarry), pair, {baseLo, e.extract(u, sum1, {0})});
    const uint32_t hi2 = e.iadd(e.iadd(baseHi, hi1), e.extract(u, sum2, {1}));
    const uint32_t handle = e.construct(uvec2(), {e.extract(u, sum2, {0}), hi2});
    // Empty: 0 (DESIGN.md).
    f.ret(e.select(uvec2(), e.ieq(kind, cu(kKindEmpty)), b.cNull(uvec2()), handle));
    f.finish();
    return f.id();
  });
}

uint32_t Ctx::fnExecute(uint32_t payload) {
  return helper("execute_" + std::to_string(payload), [&] {
    const uint32_t u = u32(), f32t = f32(), v3 = vec3();
    FunctionBuilder f(b, b.tVoid(), {ho()}, "ser_execute_" + std::to_string(payload));
    Emitter& e = f.e();
    const uint32_t obj = f.param(0);
    const uint32_t kind = e.extract(u, obj, {kMKind}), index = e.extract(u, obj, {kMSbt});
    // Empty: nothing runs (SPV_EXT_shader_invocation_reorder OpHitObjectExecuteShaderEXT).
    f.ifThen(e.op(uint32_t(Op::OpINotEqual), b.tBool(), {kind, cu(kKindEmpty)}), [&] {
      e.call(b.tVoid(), fnStoreObject(), {obj});
      e.call(b.tVoid(), fnSetMode(), {cu(kModeExecute)});
      const uint32_t info = dispatchInfo(e);
      const uint32_t selector = e.op(uint32_t(Op::OpConvertUToAccelerationStructureKHR), b.tAccelerationStructure(),
                                     {e.construct(uvec2(), {infoWord(e, info, di::kSelector), infoWord(e, info, di::kSelector + 1)})});
      auto trace = [&](uint32_t flags, uint32_t cull, uint32_t miss, uint32_t origin, float tMin, float tMax) {
        e.op0(uint32_t(Op::OpTraceRayKHR), {selector, cu(flags), cu(cull), cu(0), cu(0), miss, origin, b.cF32(tMin),
                                           b.cComposite(v3, {b.cF32(0), b.cF32(0), b.cF32(1)}), b.cF32(tMax),
                                           payload});
      };
      f.ifThen(
          e.ieq(kind, cu(kKindHit)),
          [&] {
            const uint32_t stride = infoWord(e, info, di::kHitStride);
            // Stride 0 puts every record at the region's base, which record 0's selector cell reaches.
            const uint32_t record = e.select(u, e.ieq(stride, cu(0)), cu(0), index);
            f.ifThen(
                e.ult(record, infoWord(e, info, di::kSelectorRecords)),
                [&] {
                  const uint32_t hk = e.extract(u, obj, {kMHitKind});
                  const uint32_t tri = e.op(uint32_t(Op::OpLogicalOr), b.tBool(),
                                            {e.ieq(hk, cu(0xFE)), e.ieq(hk, cu(0xFF))});
                  const uint32_t cell = e.iadd(e.imul(record, cu(2)), e.select(u, tri, cu(0), cu(1)));
                  auto coord = [&](uint32_t v) {
                    return e.op(uint32_t(Op::OpConvertUToF), f32t, {e.imul(v, cu(4))});
                  };
                  const uint32_t x = coord(e.op(uint32_t(Op::OpUMod), u, {cell, cu(1024)}));
                  const uint32_t y = coord(e.op(uint32_t(Op::OpUDiv), u, {cell, cu(1024)}));
                  trace(uint32_t(spv::RayFlagsMask::OpaqueKHR), 0xFF, cu(0), e.construct(v3, {x, y, b.cF32(-1)}),
                        0.5f, 1.5f);
                },
                [&] {
                  // Nothing runs. Outside the hit region (index * stride >= size, in 64 bits) that is the
                  // application's undefined behaviour; inside it the selector is too small (an Indirect2 trace's
                  // region is known only on the device): 1 + the index goes to the DispatchInfo for the layer to
                  // report (the largest of them, atomically).
                  const uint32_t bl = b.tBool(), pair = b.tStructFresh({u, u});
                  const uint32_t prod = e.op(uint32_t(Op::OpUMulExtended), pair, {index, stride});
                  const uint32_t lo = e.extract(u, prod, {0}), hi = e.extract(u, prod, {1});
                  const uint32_t sizeLo = infoWord(e, info, di::kHitSize), sizeHi = infoWord(e, info, di::kHitSize + 1);
                  const uint32_t inside = e.op(uint32_t(Op::OpLogicalOr), bl,
                                               {e.ult(hi, sizeHi), e.op(uint32_t(Op::OpLogicalAnd), bl,
                                                                        {e.ieq(hi, sizeHi), e.ult(lo, sizeLo)})});
                  f.ifThen(inside, [&] {
                    const uint32_t word = e.chain(b.tPtr(uint32_t(spv::StorageClass::PhysicalStorageBuffer), u), info,
                                                  {cu(0), cu(di::kBeyondSelector)});
                    // Device scope needs VulkanMemoryModelDeviceScope under the Vulkan memory model; QueueFamily
                    // is valid there (and only there).
                    const bool vulkanModel = m.memoryModel[0].ops[1] == uint32_t(spv::MemoryModel::Vulkan);
                    const uint32_t scope = cu(uint32_t(vulkanModel ? spv::Scope::QueueFamily : spv::Scope::Device));
                    e.op(uint32_t(Op::OpAtomicUMax), u, {word, scope, cu(0), e.iadd(index, cu(1))});
                  });
                });
          },
          [&] { trace(0, 0, index, b.cNull(v3), 0.0f, 1.0f); });
      e.call(b.tVoid(), fnSetMode(), {cu(kModeNone)});
    });
    f.ret();
    f.finish();
    return f.id();
  });
}

uint32_t Ctx::fnFromQuery(uint32_t rqPtrType) {
  return helper("from_query_" + std::to_string(rqPtrType), [&] {
    const uint32_t u = u32(), f32t = f32(), v3 = vec3(), bl = b.tBool();
    FunctionBuilder f(b, ho(), {rqPtrType, u, attrArray(), u}, "ser_from_query");
    Emitter& e = f.e();
    const uint32_t rq = f.param(0), sbt = f.param(1), genAttrs = f.param(2), genHitKind = f.param(3);
    const uint32_t result = f.localVar(ho()), hitKind = f.localVar(u), attrs = f.localVar(attrArray());
    const uint32_t committed = cu(1);  // RayQueryCommittedIntersectionKHR
    e.store(result, b.cNull(ho()));
    const uint32_t type = e.op(uint32_t(Op::OpRayQueryGetIntersectionTypeKHR), u, {rq, committed});
    // Committed type NONE gives an empty object (DESIGN.md: the CTS for a query never proceeded, D3D12's
    // FromRayQuery for one that committed nothing; executing it runs nothing either way, as the CTS checks).
    // The committed getters are only read when there is a committed intersection (SPV_KHR_ray_query).
    f.ifThen(e.op(uint32_t(Op::OpINotEqual), bl, {type, cu(0)}), [&] {
      auto get = [&](Op op, uint32_t t) { return e.op(uint32_t(op), t, {rq, committed}); };
      uint32_t positions = b.cNull(memberType(kMPositions));
      const bool declared = [&] {
        for (const Instruction& c : m.capabilities)
          if (c.ops[0] == uint32_t(spv::Capability::RayQueryPositionFetchKHR)) return true;
        return false;
      }();
      // The object's positions are the committed triangle's (SPV_EXT_shader_invocation_reorder,
      // OpHitObjectGetIntersectionTriangleVertexPositionsEXT: "the triangle encoded in the hit object"). A module
      // that reads them need not declare ray query position fetch itself; with the device's position fetch
      // enabled (rayTracingPositionFetch covers RayQueryPositionFetchKHR) and a ray query here, the lowering may.
      const bool fetch = declared || (opt.positionFetch && readsPositions);
      if (fetch && !declared) {
        m.capabilities.push_back({uint32_t(Op::OpCapability), {uint32_t(spv::Capability::RayQueryPositionFetchKHR)}});
        const bool named = std::any_of(m.extensions.begin(), m.extensions.end(), [](const Instruction& x) {
          return spirv::decodeString(x.ops, 0) == "SPV_KHR_ray_tracing_position_fetch";
        });
        if (!named) m.extensions.push_back({uint32_t(Op::OpExtension), spirv::encodeString("SPV_KHR_ray_tracing_position_fetch")});
      }
      const uint32_t posVar = fetch ? f.localVar(memberType(kMPositions)) : 0;
      if (fetch) e.store(posVar, positions);
      f.ifThen(
          e.ieq(type, cu(1)),
          [&] {
            // Triangles: hit kind from the facing, attributes = barycentrics (SPV_EXT_shader_invocation_reorder).
            const uint32_t front = get(Op::OpRayQueryGetIntersectionFrontFaceKHR, bl);
            e.store(hitKind, e.select(u, front, cu(0xFE), cu(0xFF)));
            const uint32_t bary = get(Op::OpRayQueryGetIntersectionBarycentricsKHR, b.tVec(f32t, 2));
            e.store(attrs, wordsToArray(e, serialize(e, bary, b.tVec(f32t, 2), "OpHitObjectRecordFromQueryEXT"), 8,
                                        attrArray(), "OpHitObjectRecordFromQueryEXT"));
            if (fetch)
              e.store(posVar, get(Op::OpRayQueryGetIntersectionTriangleVertexPositionsKHR, memberType(kMPositions)));
          },
          [&] {
            e.store(hitKind, genHitKind);
            e.store(attrs, genAttrs);
          });
      if (fetch) positions = e.load(memberType(kMPositions), posVar);
      const uint32_t obj = makeObject(
          e, {{kMKind, cu(kKindHit)},
              {kMFlags, e.op(uint32_t(Op::OpRayQueryGetRayFlagsKHR), u, {rq})},
              {kMSbt, sbt},
              {kMTMin, e.op(uint32_t(Op::OpRayQueryGetRayTMinKHR), f32t, {rq})},
              {kMTMax, get(Op::OpRayQueryGetIntersectionTKHR, f32t)},
              {kMHitKind, e.load(u, hitKind)},
              {kMCustomIndex, get(Op::OpRayQueryGetIntersectionInstanceCustomIndexKHR, u)},
              {kMInstanceId, get(Op::OpRayQueryGetIntersectionInstanceIdKHR, u)},
              {kMGeometry, get(Op::OpRayQueryGetIntersectionGeometryIndexKHR, u)},
              {kMPrimitive, get(Op::OpRayQueryGetIntersectionPrimitiveIndexKHR, u)},
              {kMWorldOrigin, e.op(uint32_t(Op::OpRayQueryGetWorldRayOriginKHR), v3, {rq})},
              {kMWorldDir, e.op(uint32_t(Op::OpRayQueryGetWorldRayDirectionKHR), v3, {rq})},
              {kMObjectOrigin, get(Op::OpRayQueryGetIntersectionObjectRayOriginKHR, v3)},
              {kMObjectDir, get(Op::OpRayQueryGetIntersectionObjectRayDirectionKHR, v3)},
              {kMObjectToWorld, get(Op::OpRayQueryGetIntersectionObjectToWorldKHR, mat43())},
              {kMWorldToObject, get(Op::OpRayQueryGetIntersectionWorldToObjectKHR, mat43())},
              {kMAttributes, e.load(attrArray(), attrs)},
              {kMPositions, positions}});
      e.store(result, obj);
    });
    f.ret(e.load(ho(), result));
    f.finish();
    return f.id();
  });
}

}  // namespace serlayer::lower
