// The ray as traversal sees it inside one instance (object space), with bounds on how far a float32
// implementation's own view of it (and of the instance matrices) can be from the exact one.
//
// Ray Intersection Candidate Determination: "A ray that intersects an instance will be transformed into the
// space of the instance"; the note there asks implementations to transform "from the origin for each
// instance independently", so the bounds below are per instance and never accumulate across instances.
// t is shared between spaces: the object-space direction is the transformed, NOT normalized, direction.
#pragma once

#include <glm/mat4x3.hpp>
#include <glm/vec3.hpp>

#include "framework/reference/matrix.h"
#include "framework/scene/scene.h"

namespace ser {

struct ObjectRay {
  glm::dvec3 origin{0};     // exact gl_ObjectRayOriginEXT: worldToObject applied to the world origin
  glm::dvec3 direction{0};  // exact gl_ObjectRayDirectionEXT
  Affine objectToWorld;     // the instance transform, exactly as stored
  Affine worldToObject;     // its exact inverse

  // Error bounds (ERROR_ANALYSIS.md section 2), all absolute and per component.
  double conditionNumber = 1;  // kappa_inf of the linear part
  double inverseError = 0;     // e_inv: normwise relative error of a float-computed inverse
  double originError = 0;      // E_o
  double directionError = 0;   // E_d
};

// Throws std::invalid_argument for a singular transform.
ObjectRay objectRayFor(const Transform& transform, const Ray& ray);

// Per-entry bounds for gl_ObjectToWorldEXT and gl_WorldToObjectEXT (ERROR_ANALYSIS.md section 2).
glm::dmat4x3 objectToWorldError(const ObjectRay& r);
glm::dmat4x3 worldToObjectError(const ObjectRay& r);

}  // namespace ser
