// The row scene's numbers, shared by shaders/ser_row.glsl and framework/ser/row.h (which describes the
// scene): primitive k covers x in [k, k + 0.5] at z = 2 in object space, the row instance (instance 1:
// framework/ser/row.h) moves it by kRowShift along x, ray k starts under primitive k (rays kRowPrimitives..
// miss), and each primitive has words rowWord(k, j) that its shaders report.
#ifndef SER_ROW_H
#define SER_ROW_H
#include "cpp_glsl.h"
#include "pcg_hash.h"
SER_SHARED_BEGIN

SER_CONST uint kRowPrimitives = 16u;
SER_CONST uint kRowRays = 18u;
SER_CONST uint kRowWords = 32u;        // written per ray
SER_CONST uint kRowControlWords = 8u;  // the control buffer
SER_CONST float kRowShift = 64.0;      // the instance's translation along x
// What the closest-hit and miss record-from-query probes leave in their incoming payload
// (shaders/ser_query_stage.glsl).
SER_CONST uint kQueryStageMarker = 0x5157u;

// Word j of primitive k; a float lane gets finite, normal float bits.
SER_FN uint rowWord(uint k, uint j, bool floatLane) {
  const uint w = pcgHash(k * 8u + j);
  return floatLane ? finiteFloatBits(w) : w;
}

SER_SHARED_END
#endif  // SER_ROW_H
