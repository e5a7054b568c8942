// The scene-capture record: everything closest-hit and miss can see of one ray. Mirrors CaptureRecord in
// cases/scene_capture.h (scalar layout, sizes checked by static_assert there).
struct CaptureRecord {
  uint shader;        // 1: closest-hit ran, 2: miss ran, 0xDEAD: neither (skip-closest-hit)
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
  mat4x3 objectToWorld;
  mat4x3 worldToObject;
  vec4 attributes;    // triangles: barycentrics in .xy; sphere program: object-space normal in .xyz
};
