// Shared by the smoke case's shaders: the payload and the per-ray output (mirrors SmokeOutput in
// cases/smoke.cpp).
struct SmokeOutput {
  uint hit;
  float t;
  uint primitiveId;
  uint missIndex;
  vec2 barycentrics;
};
