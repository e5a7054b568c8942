// The SER program fuzzer's protocol (framework/fuzz): the payload its executed shaders fill, shared by
// shaders/fuzz*.{rgen,rchit,rmiss} and the CPU interpreter (framework/fuzz/interpret.cpp).
#ifndef SER_FUZZ_H
#define SER_FUZZ_H
#include "cpp_glsl.h"
SER_SHARED_BEGIN

// Payload words: 0 the chain (fuzzChain of what came in and the tag of the shader that ran), 1 primitive,
// 2 instance id, 3 custom index, 4 geometry, 5 hit kind, 6 gl_RayTmaxEXT (a closest-hit's is its hit t),
// 7 gl_RayTminEXT, 8-10 world origin, 11-13 world direction, 14 gl_IncomingRayFlagsEXT, 15-17 the hit's
// attributes (triangle: u, v, 0), 18-20 object origin. A miss leaves kFuzzNoValue | word in the hit-only words.
SER_CONST uint kFuzzPayloadWords = 21u;
SER_CONST uint kFuzzTagTriangle = 0x1000u;  // | the hit record the closest-hit ran for
SER_CONST uint kFuzzTagSphere = 0x2000u;
SER_CONST uint kFuzzTagMiss = 0x3000u;      // | the miss record
SER_CONST uint kFuzzNoValue = 0xFFFF0000u;
SER_CONST uint kFuzzNoRecord = 0xDEADBEEFu;  // what the program writes for the record handle of an empty object
SER_CONST uint kFuzzLanes = 32u;

// What NV record-hit is given for one lane's ray slot (the hit a trace of that ray makes, by the reference model):
// rays[slot]'s twin. valid 0: the ray hits nothing the model is sure of, and the lane records an empty object.
struct FuzzHitInput {
  int instanceId;
  int primitiveId;
  int geometryIndex;
  uint hitKind;
  float t;
  vec3 attributes;
  uint sbtRecordIndex;  // the record hitObjectRecordHitWithIndexNV names (the hit's own xor the statement's value)
  uint valid;
};

// Each run multiplies the word by an odd constant and adds its tag: a shader that runs twice, or not at all,
// or for another record, leaves another word.
SER_FN uint fuzzChain(uint before, uint tag) { return before * 747796405u + tag; }

SER_SHARED_END
#endif  // SER_FUZZ_H
