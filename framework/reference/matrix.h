// Affine transforms in double precision: the instance transform read exactly from its floats, its inverse,
// and the helpers the error bounds need (infinity norms, condition number).
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/mat4x3.hpp>
#include <glm/vec3.hpp>

#include "framework/scene/scene.h"

namespace ser {

// p -> linear * p + translation. glm is column-major: linear[column][row].
struct Affine {
  glm::dmat3 linear{1.0};
  glm::dvec3 translation{0.0};
};

// The exact value of a VkTransformMatrixKHR-style row-major 3x4 float matrix.
Affine affineOf(const Transform& t);

// The exact inverse up to double rounding (cofactors). Throws std::invalid_argument for a singular matrix:
// the instance transform must be invertible (Ray Intersection Candidate Determination).
Affine inverseOf(const Affine& a);

glm::dvec3 applyPoint(const Affine& a, glm::dvec3 p);
glm::dvec3 applyVector(const Affine& a, glm::dvec3 v);

// As gl_ObjectToWorldEXT / gl_WorldToObjectEXT present it: 4 columns of 3 (the 4th is the translation).
glm::dmat4x3 mat4x3Of(const Affine& a);

double normInf(glm::dvec3 v);        // max |v_i|
double normInf(const glm::dmat3& m);  // max row sum of |m_ij|
double norm1(glm::dvec3 v);          // sum |v_i|

}  // namespace ser
