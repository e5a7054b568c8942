// The coherence hints a hinted reorder is given, by number in the control buffer: hintFor in
// ser_probe.glsl and ser_reorder.rgen turns the number into the hint; ProbeHint and HintKind
// (framework/ser/probe.h, reorder.h) are these numbers.
#ifndef SER_HINT_KIND_H
#define SER_HINT_KIND_H
#include "cpp_glsl.h"
SER_SHARED_BEGIN

SER_CONST uint kHintZero = 0u;
SER_CONST uint kHintAllOnes = 1u;          // 0xFFFFFFFF
SER_CONST uint kHintAboveBits = 2u;        // only bits at or above the bit count set: all ignored
SER_CONST uint kHintUniform = 3u;          // one value for every lane
SER_CONST uint kHintPerLane = 4u;          // a different value per lane
SER_CONST uint kHintInstanceId = 5u;       // what the hit object hit (the probe only)
SER_CONST uint kHintGeometryIndex = 6u;
SER_CONST uint kHintSbtRecord = 7u;

SER_SHARED_END
#endif  // SER_HINT_KIND_H
