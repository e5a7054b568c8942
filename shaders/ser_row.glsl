// The row scene (framework/ser/row.h; its numbers in ser_row.h): bindings and the rays, for every stage of
// the attribute, SBT-index and trace-payload pipelines.
#include "ser_row.h"
layout(set = 0, binding = 0) uniform accelerationStructureEXT tlas;
layout(set = 0, binding = 1, scalar) buffer Words { uint words[]; };
layout(set = 0, binding = 2, scalar) readonly buffer Control { uint control[kRowControlWords]; };

vec3 rowOrigin(uint i) { return vec3(i < kRowPrimitives ? kRowShift + float(i) + 0.125 : -4.0, 0.125, 0.0); }
const vec3 kRowDirection = vec3(0.0, 0.0, 1.0);
