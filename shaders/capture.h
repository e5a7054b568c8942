// The scene-capture record: everything closest-hit and miss can see of one ray (scalar layout), as the
// capture shaders and the probe's executed shaders write it and framework/capture/capture.h reads it.
#ifndef SER_CAPTURE_H
#define SER_CAPTURE_H
#include "cpp_glsl.h"
SER_SHARED_BEGIN

// CaptureRecord::shader: which shader wrote the record.
SER_CONST uint kCaptureHit = 1u;
SER_CONST uint kCaptureMiss = 2u;
SER_CONST uint kCaptureNone = 0xDEADu;  // neither ran (SkipClosestHitShader on a hit): what raygen leaves

struct CaptureRecord {
  uint shader;        // kCaptureHit, kCaptureMiss or kCaptureNone
  uint shaderRecord;  // the id stored in the SBT record of the shader that ran (hit group or miss index)
  uint instanceId;
  uint instanceCustomIndex;
  uint geometryIndex;
  uint primitiveId;
  uint hitKind;
  uint rayFlags;      // gl_IncomingRayFlagsEXT
  float tMin;
  float tMax;         // gl_RayTmaxEXT: the hit t in closest-hit, the ray's tMax in miss
  float t;            // gl_HitTEXT
  vec3 worldOrigin;
  vec3 worldDirection;
  vec3 objectOrigin;
  vec3 objectDirection;
  mat4x3 objectToWorld;  // column-major, 4 columns of 3
  mat4x3 worldToObject;
  vec4 attributes;    // triangles: barycentrics in .xy; sphere program: object-space normal in .xyz
};

SER_SHARED_END
#endif  // SER_CAPTURE_H
