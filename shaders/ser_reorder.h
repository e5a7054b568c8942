// The words ser_reorder.rgen writes per invocation, shared with framework/ser/reorder.h: the state made
// before reorderThread, written before it (from word 0) and after it (from kAfter), then the checks. Each
// state value comes from stateSeed(i, word); reorder.cpp's CPU mirror gives the words it must hold.
#ifndef SER_REORDER_H
#define SER_REORDER_H
#include "cpp_glsl.h"
#include "pcg_hash.h"
SER_SHARED_BEGIN

SER_CONST uint kReorderWords = 96u;  // per invocation
SER_CONST uint kAfter = 48u;         // where the state after the reorder starts
// The first word of each state value (the count in brackets).
SER_CONST uint kWordBool = 0u;
SER_CONST uint kWordInt = 1u;
SER_CONST uint kWordUint = 2u;
SER_CONST uint kWordFloat = 3u;
SER_CONST uint kWordVec4 = 4u;    // [4]
SER_CONST uint kWordIvec3 = 8u;   // [3]
SER_CONST uint kWordMat4 = 11u;   // [16], column-major
SER_CONST uint kWordArray = 27u;  // [2]: two dynamically indexed reads of a uint[8]
SER_CONST uint kWordStruct = 29u; // [4]: uint, float, vec2
SER_CONST uint kWordLaunch = 33u; // [2]: launch id and size
SER_CONST uint kWordInt64 = 35u;  // [2]: low word first (wide keys only)
SER_CONST uint kWordFloat64 = 37u;  // [2]: low word first (wide keys only)
SER_CONST uint kNarrowStateWords = 35u;  // state words without int64 and float64
SER_CONST uint kStateWords = 39u;
SER_CONST uint kArraySeeds = 40u;  // the uint[8]'s element k is stateSeed(i, kArraySeeds + k)
// After the reorder: how many reorders ran, the subgroup seen two ways, and a per-invocation slot that each
// side increments once.
SER_CONST uint kReordersWord = 90u, kSubgroupSizeWord = 91u, kSubgroupAddWord = 92u, kBallotWord = 93u,
               kSlotWord = 94u;

SER_FN uint stateSeed(uint i, uint k) { return pcgHash(i * 64u + k); }
// The high word of a finite double from hash bits x: sign and the top of the mantissa kept, exponent 2^-1.
SER_FN uint finiteDoubleHighBits(uint x) { return (x & 0x800FFFFFu) | 0x3FE00000u; }

SER_SHARED_END
#endif  // SER_REORDER_H
