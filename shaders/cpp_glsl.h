// One header, two languages: the layouts and constants in shaders/*.h are compiled both as GLSL (embedded
// like the other shader files, included by the shaders) and as C++ (included by framework/), so that each
// is written once. This shim gives C++ GLSL's type names with scalar block layout (GLM's types: 4-byte
// aligned, no padding), and both languages the few words that differ. framework/tests/shader_layout_test.cpp
// checks every shared struct's offsets in the compiled SPIR-V against offsetof.
#ifndef SER_CPP_GLSL_H
#define SER_CPP_GLSL_H

#ifdef __cplusplus
#include <cstdint>

#include <glm/mat4x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace ser::glsl {
using uint = std::uint32_t;
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using mat4x3 = glm::mat4x3;
}  // namespace ser::glsl

// A shared header's declarations: C++ puts them in namespace ser, with GLSL's type names in scope.
#define SER_SHARED_BEGIN namespace ser { using namespace glsl;
#define SER_SHARED_END }
#define SER_CONST inline constexpr  // a constant both languages fold
#define SER_FN inline               // a function both languages compile
#else
#define SER_SHARED_BEGIN
#define SER_SHARED_END
#define SER_CONST const
#define SER_FN
#endif

#endif  // SER_CPP_GLSL_H
