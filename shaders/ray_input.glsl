// One traceRayEXT call's arguments; mirrors ser::Ray (framework/scene/scene.h), scalar layout,
// checked by static_assert in framework/vk/shader_layout.h.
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
