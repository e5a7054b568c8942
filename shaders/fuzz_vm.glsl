// The interpreter of generated programs (framework/fuzz/bytecode.h), included by the stage that runs them:
// fuzz_vm.rgen (ray generation) and fuzz_vm.rchit / fuzz_vm.rmiss (the closest-hit and miss a launcher's ray
// reaches, fuzz_vm_launch.rgen). Program gl_LaunchIDEXT.y, lane gl_LaunchIDEXT.x, runs its instructions
// (shaders/fuzz_vm.h) as fuzz.rgen would run its compiled body: the same rays, the same words at the same places.
// Every operand but a payload or attribute location (GLSL wants those constant) is read from the instruction;
// the getter, reorder form, hint and condition numbers are those of framework/fuzz/program.h's enums. Outside
// ray generation the encoder leaves no reorder (reorderThread and the fused forms are ray generation's alone).
// QUERIES 1 (EXT only, a device with ray queries): record-from-query from a query; 0: from that ray's trace.
#include "ser_dialect.glsl"
#include "ray_input.glsl"
#include "fuzz.h"
#include "fuzz_vm.h"

struct FuzzPayload {
  uint w[kFuzzPayloadWords];
};
layout(set = 0, binding = 0) uniform accelerationStructureEXT tlas;
layout(set = 0, binding = 1, scalar) readonly buffer Rays { RayInput rays[]; };
layout(set = 0, binding = 5, scalar) buffer Out { uint outWords[]; };
layout(set = 0, binding = 6, scalar) readonly buffer Control { uint ctrl[]; };
layout(set = 0, binding = 7, scalar) readonly buffer Code { uint code[]; };
layout(set = 0, binding = 8, scalar) readonly buffer Programs { FuzzVmProgram programs[]; };
layout(set = 0, binding = 9, scalar) readonly buffer HitInputs { FuzzHitInput hitInputs[]; };  // rays' twins
layout(buffer_reference, std430) readonly buffer ShaderRecordRef { uint id; };
layout(location = 0) rayPayloadEXT FuzzPayload p0;
layout(location = 1) rayPayloadEXT FuzzPayload p1;
layout(location = 2) rayPayloadEXT uvec2 pt;
layout(location = 0) hitObjectAttribute vec2 triangleAttributes;
layout(location = 1) hitObjectAttribute vec3 sphereAttributes;

uint lane, rayBase, outBase, controlBase;
// The enclosing loop's iteration space (generated loops do not nest).
bool inLoop = false;
uint i0 = 0u, loopRays = 0u, loopRayStride = 0u, loopWords = 0u, loopWordStride = 0u;

uint rayAt(uint rel) { return rayBase + (inLoop ? loopRays + rel + i0 * loopRayStride : rel); }
uint wordAt(uint rel) { return outBase + (inLoop ? loopWords + rel + i0 * loopWordStride : rel); }
bool isTriangleKind(uint kind) { return kind == 0xFEu || kind == 0xFFu; }

// The trace arguments: a literal's value where its bit is set, else the lane's ray's.
uint argOf(uint at, uint bit, uint k, uint fromRay) {
  return (code[at + kVmLiteral] & bit) != 0u ? code[at + kVmArgs + k] : fromRay;
}

void dumpPayload(uint pl, uint w) {
  for (uint k = 0u; k < kFuzzPayloadWords; ++k) outWords[w + k] = pl == 0u ? p0.w[k] : p1.w[k];
}

void putVec(uint w, vec3 v) {
  for (uint k = 0u; k < 3u; ++k) outWords[w + k] = floatBitsToUint(v[k]);
}

void putMat(uint w, mat4x3 m) {
  for (uint c = 0u; c < 4u; ++c)
    for (uint r = 0u; r < 3u; ++r) outWords[w + c * 3u + r] = floatBitsToUint(m[c][r]);
}

// The program of gl_LaunchIDEXT.y for lane gl_LaunchIDEXT.x, in whatever stage includes this.
void runProgram() {
  lane = gl_LaunchIDEXT.x;
  const FuzzVmProgram prog = programs[gl_LaunchIDEXT.y];
  rayBase = prog.rays + lane * prog.raysPerLane;
  outBase = prog.outWord + lane * prog.wordsPerLane;
  controlBase = prog.control;
  HitObject h[3];
  for (uint k = 0u; k < 3u; ++k) hoRecordEmpty(h[k]);
  for (uint k = 0u; k < kFuzzPayloadWords; ++k) {
    p0.w[k] = prog.p0 + k * 0x01000193u;
    p1.w[k] = prog.p1 + k * 0x01000193u;
  }
  pt = uvec2(prog.pt0, prog.pt1);
  uint pc = 0u, loopCount = 0u;
  for (uint step = 0u; step < kFuzzVmMaxSteps; ++step) {
    const uint at = (prog.code + pc) * kFuzzVmWords;
    const uint op = code[at + kVmOp];
    if (op == kVmEnd) break;
    const uint o = code[at + kVmObject], pl = code[at + kVmPayload];
    ++pc;
    // The hint of a reorder (the fused forms' too), by framework/fuzz/program.h's HintExpr.
    uint hint = code[at + kVmHintValue];
    if (op == kVmReorder || op == kVmReorderExecute || op == kVmTraceReorderExecute) {
      const uint kind = code[at + kVmHint];
      if (kind == 1u) hint = lane;
      else if (kind == 2u) hint = uint(hoGetPrimitiveIndex(h[o]));
      else if (kind == 3u) hint = lane * (hint | 1u);
    }
    if (op == kVmRecordEmpty) {
      hoRecordEmpty(h[o]);
    } else if (op == kVmTrace || op == kVmRecordMiss || op == kVmTraceReorderExecute) {
      const RayInput r = rays[rayAt(code[at + kVmRay])];
      const uint flags = argOf(at, 1u, 0u, r.flags), cull = argOf(at, 2u, 1u, r.cullMask);
      const uint offset = argOf(at, 4u, 2u, r.sbtOffset), stride = argOf(at, 8u, 3u, r.sbtStride);
      const uint miss = argOf(at, 16u, 4u, r.missIndex);
      if (op == kVmRecordMiss) {
        hoRecordMiss(h[o], flags, miss, r.origin, r.tMin, r.direction, r.tMax);
      } else if (op == kVmTrace) {
        const uint w = code[at + kVmWord];
        if (pl == 0u) {
          hoTraceRay(h[o], tlas, flags, cull, offset, stride, miss, r.origin, r.tMin, r.direction, r.tMax, 0);
          if (w != kVmNoWord) outWords[wordAt(w)] = p0.w[0];
        } else if (pl == 1u) {
          hoTraceRay(h[o], tlas, flags, cull, offset, stride, miss, r.origin, r.tMin, r.direction, r.tMax, 1);
          if (w != kVmNoWord) outWords[wordAt(w)] = p1.w[0];
        } else {
          hoTraceRay(h[o], tlas, flags, cull, offset, stride, miss, r.origin, r.tMin, r.direction, r.tMax, 2);
          if (w != kVmNoWord) outWords[wordAt(w)] = pt.x;
        }
      } else {
#if defined(SER_EXT) && defined(FUZZ_VM_RAYGEN)
        const bool hinted = code[at + kVmSelect] == 4u;
        const uint bits = code[at + kVmBits];
        if (pl == 0u) {
          if (hinted) hoTraceReorderExecute(h[o], tlas, flags, cull, offset, stride, miss, r.origin, r.tMin, r.direction, r.tMax, hint, bits, 0);
          else hoTraceReorderExecute(h[o], tlas, flags, cull, offset, stride, miss, r.origin, r.tMin, r.direction, r.tMax, 0);
        } else {
          if (hinted) hoTraceReorderExecute(h[o], tlas, flags, cull, offset, stride, miss, r.origin, r.tMin, r.direction, r.tMax, hint, bits, 1);
          else hoTraceReorderExecute(h[o], tlas, flags, cull, offset, stride, miss, r.origin, r.tMin, r.direction, r.tMax, 1);
        }
        dumpPayload(pl, wordAt(code[at + kVmWord]));
#endif
      }
    } else if (op == kVmRecordHit) {
      const uint slot = rayAt(code[at + kVmRay]);
      const RayInput r = rays[slot];
      const uint value = code[at + kVmValue];
#if defined(SER_EXT)
      // EXT has no record-hit: the trace that makes that hit, then the index as NV's WithIndex names it.
      hoTraceRay(h[o], tlas, r.flags, r.cullMask, r.sbtOffset, r.sbtStride, r.missIndex, r.origin, r.tMin, r.direction, r.tMax, 2);
      if (value != 0u && !hoIsEmpty(h[o])) hoSetSbtRecordIndex(h[o], hoGetSbtRecordIndex(h[o]) ^ value);
#else
      const FuzzHitInput hi = hitInputs[slot];
      if (hi.valid == 0u) {
        hoRecordEmpty(h[o]);
      } else if (isTriangleKind(hi.hitKind)) {
        triangleAttributes = hi.attributes.xy;
        if (value != 0u)
          hoRecordHitWithIndex(h[o], tlas, hi.instanceId, hi.primitiveId, hi.geometryIndex, hi.hitKind, hi.sbtRecordIndex, r.origin, r.tMin, r.direction, hi.t, 0);
        else
          hoRecordHit(h[o], tlas, hi.instanceId, hi.primitiveId, hi.geometryIndex, hi.hitKind, r.sbtOffset & 0xFu, r.sbtStride & 0xFu, r.origin, r.tMin, r.direction, hi.t, 0);
      } else {
        sphereAttributes = hi.attributes;
        if (value != 0u)
          hoRecordHitWithIndex(h[o], tlas, hi.instanceId, hi.primitiveId, hi.geometryIndex, hi.hitKind, hi.sbtRecordIndex, r.origin, r.tMin, r.direction, hi.t, 1);
        else
          hoRecordHit(h[o], tlas, hi.instanceId, hi.primitiveId, hi.geometryIndex, hi.hitKind, r.sbtOffset & 0xFu, r.sbtStride & 0xFu, r.origin, r.tMin, r.direction, hi.t, 1);
      }
#endif
    } else if (op == kVmRecordFromQuery) {
      const uint slot = rayAt(code[at + kVmRay]);
      const RayInput r = rays[slot];
      const FuzzHitInput hi = hitInputs[slot];
      if (hi.valid == 0u) {
        hoRecordEmpty(h[o]);
      } else {
#if defined(SER_EXT) && defined(FUZZ_VM_QUERIES_1)
        // A query that confirms every candidate (its ray skips AABBs: triangles only), recorded naming a record.
        rayQueryEXT q;
        rayQueryInitializeEXT(q, tlas, r.flags, r.cullMask, r.origin, r.tMin, r.direction, r.tMax);
        while (rayQueryProceedEXT(q)) rayQueryConfirmIntersectionEXT(q);
        hoRecordFromQuery(h[o], q, hi.sbtRecordIndex, 0);
#else
        // NV has no queries (nor, QUERIES 0, the device: the EXT form is then that trace too): the trace of that ray.
        hoTraceRay(h[o], tlas, r.flags, r.cullMask, r.sbtOffset, r.sbtStride, r.missIndex, r.origin, r.tMin, r.direction, r.tMax, 2);
#endif
      }
    } else if (op == kVmSetIndex) {
#if defined(SER_EXT)
      if (!hoIsEmpty(h[o])) hoSetSbtRecordIndex(h[o], hoGetSbtRecordIndex(h[o]) ^ code[at + kVmValue]);
#endif
    } else if (op == kVmGet) {
      const uint w = wordAt(code[at + kVmWord]);
      switch (code[at + kVmSelect]) {
        case 0u: outWords[w] = hoIsHit(h[o]) ? 1u : 0u; break;
        case 1u: outWords[w] = hoIsMiss(h[o]) ? 1u : 0u; break;
        case 2u: outWords[w] = hoIsEmpty(h[o]) ? 1u : 0u; break;
        case 3u: outWords[w] = floatBitsToUint(hoGetRayTMin(h[o])); break;
        case 4u: outWords[w] = floatBitsToUint(hoGetRayTMax(h[o])); break;
    #if defined(SER_EXT)
        case 5u: outWords[w] = hoGetRayFlags(h[o]); break;
    #endif
        case 6u: putVec(w, hoGetWorldRayOrigin(h[o])); break;
        case 7u: putVec(w, hoGetWorldRayDirection(h[o])); break;
        case 8u: putVec(w, hoGetObjectRayOrigin(h[o])); break;
        case 9u: putVec(w, hoGetObjectRayDirection(h[o])); break;
        case 10u: putMat(w, hoGetObjectToWorld(h[o])); break;
        case 11u: putMat(w, hoGetWorldToObject(h[o])); break;
        case 12u: outWords[w] = uint(hoGetInstanceCustomIndex(h[o])); break;
        case 13u: outWords[w] = uint(hoGetInstanceId(h[o])); break;
        case 14u: outWords[w] = uint(hoGetGeometryIndex(h[o])); break;
        case 15u: outWords[w] = uint(hoGetPrimitiveIndex(h[o])); break;
        case 16u: outWords[w] = hoGetHitKind(h[o]); break;
        case 17u: {
          vec3 a;
          if (isTriangleKind(hoGetHitKind(h[o]))) {
            hoGetAttributes(h[o], 0);
            a = vec3(triangleAttributes, 0.0);
          } else {
            hoGetAttributes(h[o], 1);
            a = sphereAttributes;
          }
          putVec(w, a);
          break;
        }
        case 18u: outWords[w] = hoGetSbtRecordIndex(h[o]); break;
        case 19u:
          // An empty object names no record: its handle is not read through.
          if (hoIsEmpty(h[o])) outWords[w] = kFuzzNoRecord;
          else outWords[w] = ShaderRecordRef(hoGetShaderRecordBufferHandle(h[o])).id;
          break;
        default: break;
      }
    } else if (op == kVmReorder) {
#if defined(FUZZ_VM_RAYGEN)
      const uint form = code[at + kVmSelect], bits = code[at + kVmBits];
      // The fused forms' parts (NV) name theirs as ReorderForm::None (reorderThread(h)) and Hinted.
      if (form == 0u) reorderThread(hint, bits);
      else if (form == 1u || form == 3u) reorderThread(h[o]);
      else reorderThread(h[o], hint, bits);
#endif
    } else if (op == kVmExecute || op == kVmReorderExecute) {
      if (op == kVmExecute) {
        if (pl == 0u) hoExecute(h[o], 0);
        else hoExecute(h[o], 1);
      } else {
#if defined(SER_EXT) && defined(FUZZ_VM_RAYGEN)
        const bool hinted = code[at + kVmSelect] == 4u;
        const uint bits = code[at + kVmBits];
        if (pl == 0u) {
          if (hinted) hoReorderExecute(h[o], hint, bits, 0);
          else hoReorderExecute(h[o], 0);
        } else {
          if (hinted) hoReorderExecute(h[o], hint, bits, 1);
          else hoReorderExecute(h[o], 1);
        }
#endif
      }
      dumpPayload(pl, wordAt(code[at + kVmWord]));
    } else if (op == kVmSetPayload) {
      const uint v = code[at + kVmValue];
      if (pl == 0u) p0.w[0] = v;
      else if (pl == 1u) p1.w[0] = v;
      else pt.x = v;
    } else if (op == kVmIf) {
      // Conditions by framework/fuzz/program.h's Cond.
      const uint a = code[at + kVmValue], b = code[at + kVmLiteral], c = code[at + kVmSelect];
      const bool taken = c == 0u ? ctrl[controlBase + a] != 0u
                       : c == 1u ? lane % a == b
                       : c == 2u ? hoIsHit(h[a])
                       : c == 3u ? hoIsMiss(h[a])
                       : c == 4u ? !hoIsEmpty(h[a])
                       : ((i0 + lane) & 1u) == a;
      if (!taken) pc = code[at + kVmRay];
    } else if (op == kVmJump) {
      pc = code[at + kVmRay];
    } else if (op == kVmLoop) {
      const uint n = code[at + kVmValue];
      loopCount = code[at + kVmLiteral] != 0u ? 1u + lane % n : n;
      loopRays = code[at + kVmRay];
      loopRayStride = code[at + kVmArgs];
      loopWords = code[at + kVmWord];
      loopWordStride = code[at + kVmArgs + 1u];
      i0 = 0u;
      inLoop = true;
    } else if (op == kVmLoopEnd) {
      if (++i0 < loopCount) {
        pc = code[at + kVmRay];
      } else {
        inLoop = false;
        i0 = 0u;
      }
    }
  }
}
