// The divergent scene of the reorder activity cases and the SER benchmark (its numbers in ser_activity.h,
// shared with framework/ser/activity.h): a kActivityGridSide x kActivityGridSide grid of unit quads, one
// instance each, spaced 2 apart in the z = 0 plane; instance t uses material activityMaterial(t), which is
// also its SBT hit record and its closest-hit shader (ser_activity.rchit, one module per material). Ray i
// aims at a pseudo-random instance (or, one ray in eight, at the gap beside it: a miss), so neighbouring
// lanes run different shaders.
//
// Bindings: 0 TLAS, 1 one result word per ray (what the executed shader computed), 2 activity records
// (kActivityWords per ray; only written when recording).

#include "ser_activity.h"

struct ActivityPayload {
  uint key;    // the material whose shader ran (kActivityMissKey: the miss shader)
  uint value;  // what it computed
};

// Ray i: straight down +z from z = -1 onto the centre of its target instance, jittered by at most a quarter
// of the quad's half-size away from any edge; a miss ray aims at the empty corner between four quads.
void activityRay(uint i, out vec3 origin, out vec3 direction) {
  const uint h = pcgHash(i);
  const uint target = h % kActivityInstances;
  const bool miss = ((h >> 16u) & 7u) == 0u;
  const vec2 centre = vec2(float(target % kActivityGridSide), float(target / kActivityGridSide)) * 2.0;
  const vec2 jitter = (vec2(float((h >> 20u) & 15u), float((h >> 24u) & 15u)) / 15.0 - 0.5) * 0.25;
  origin = vec3(centre + (miss ? vec2(1.0) : jitter), -1.0);
  direction = vec3(0.0, 0.0, 1.0);
}
