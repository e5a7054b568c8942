// Type-driven (de)serialization of SPIR-V values to 32-bit words: 32-bit scalars, vectors, matrices,
// arrays, structs, tightly packed in member order. Used for hit attributes and for HitObjectValue <-> slot.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "layer/spirv/builder.h"

namespace serlayer::lower {

// Words `type` takes; throws LoweringError (naming `opName`) for 64-bit, 16-bit, 8-bit, bool, pointer,
// runtime-array or opaque members.
uint32_t wordCount(const spirv::Builder& b, uint32_t type, const std::string& opName);
// uint word ids of `value`.
std::vector<uint32_t> serialize(spirv::Emitter& e, uint32_t value, uint32_t type, const std::string& opName);
// A value of `type` from words[pos...]; advances pos.
uint32_t deserialize(spirv::Emitter& e, const std::vector<uint32_t>& words, size_t& pos, uint32_t type,
                     const std::string& opName);
// `value` (of `from`) as `to`: the same after signedness bitcasts and rebuilding composites of equal shape;
// a mat4x3 to mat3x4 is transposed.
uint32_t convert(spirv::Emitter& e, uint32_t value, uint32_t from, uint32_t to, const std::string& opName);
// Serialized attributes padded (zero) to `n` words, as an array value of type `arrayType`.
uint32_t wordsToArray(spirv::Emitter& e, std::vector<uint32_t> words, uint32_t n, uint32_t arrayType,
                      const std::string& opName);

}  // namespace serlayer::lower
