// The smoke case's per-ray output (scalar layout), its shaders' payload too; shared with cases/smoke.cpp.
#ifndef SER_SMOKE_H
#define SER_SMOKE_H
#include "cpp_glsl.h"
SER_SHARED_BEGIN

struct SmokeOutput {
  uint hit;  // 1 closest-hit, 0 miss; raygen's 0xDEAD stays when neither ran
  float t;
  uint primitiveId;
  uint missIndex;
  vec2 barycentrics;
};

SER_SHARED_END
#endif  // SER_SMOKE_H
