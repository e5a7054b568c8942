// One traceRayEXT call's arguments; mirrors ser::Ray (framework/scene/scene.h), scalar layout,
// checked against it in framework/tests/shader_layout_test.cpp.
struct RayInput {
  vec3 origin;
  float tMin;
  vec3 direction;
  float tMax;
  uint flags;
  uint cullMask;
  uint sbtOffset;
  uint sbtStride;
  uint missIndex;
};
