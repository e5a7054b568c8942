// The words the lowered shaders read and the runtime writes (DESIGN.md, "What the shaders read"): one
// definition for both sides. All words are 32-bit; an address is two words, low then high.
#pragma once

#include <cstdint>

namespace serlayer::dispatch_info {

// DispatchInfo, one per vkCmdTraceRays(Indirect,Indirect2)KHR of a lowered pipeline.
inline constexpr uint32_t kSideBuffer = 0;       // 0-1: the queue's side buffer (written at the submit)
inline constexpr uint32_t kSideCapacity = 2;     // slots per word array of that buffer
inline constexpr uint32_t kSideWords = 3;        // words per slot of that buffer
inline constexpr uint32_t kSelector = 4;         // 4-5: the selector TLAS (0 when none)
inline constexpr uint32_t kSelectorRecords = 6;  // its record count
inline constexpr uint32_t kHandleSize = 7;       // shaderGroupHandleSize
// Words 8-19: the miss and hit regions as VkTraceRaysIndirectCommand2KHR holds them from its
// missShaderBindingTableAddress on (address, size, stride, 64 bits each), so that an Indirect2 trace copies them
// from its command on the device in one region; the host writes them for the other traces. Strides are below
// 2^32 (maxShaderGroupStride): the shaders read the low word.
inline constexpr uint32_t kSbtRegions = 8;
inline constexpr uint32_t kSbtRegionWords = 12;
inline constexpr uint32_t kMissBase = 8;         // 8-9: miss region base address
inline constexpr uint32_t kMissSize = 10;        // 10-11
inline constexpr uint32_t kMissStride = 12;      // 12-13
inline constexpr uint32_t kHitBase = 14;         // 14-15: hit region base address
inline constexpr uint32_t kHitSize = 16;         // 16-17
inline constexpr uint32_t kHitStride = 18;       // 18-19
inline constexpr uint32_t kTlasListCount = 20;   // entries of the TLAS list, after the descriptor entries
inline constexpr uint32_t kEntryTable = 21;      // 21-22: the AS entry table
// Written by the shaders: 1 + the largest hit record index an execute found inside the hit region but at or
// beyond the selector's records (nothing ran for it); 0 when none. The host reads it once the command buffer
// is no longer pending (its reset, begin or free, the device's destruction).
inline constexpr uint32_t kBeyondSelector = 23;
inline constexpr uint32_t kHeaderWords = 24;
// Where the copied words start in VkTraceRaysIndirectCommand2KHR (offsetof missShaderBindingTableAddress).
inline constexpr uint32_t kIndirect2SbtOffset = 16;

// An AS entry of the table, kEntryWords words.
inline constexpr uint32_t kEntryWords = 8;
inline constexpr uint32_t kEntryAddress = 0;        // 0-1: the AS's device address
inline constexpr uint32_t kEntryInstances = 2;      // 2-3: the layer's copy of its instances
inline constexpr uint32_t kEntryInstanceCount = 4;  // instances in that copy (5-7 reserved)

// VkAccelerationStructureInstanceKHR in the copy, in words.
inline constexpr uint32_t kInstanceWords = 16;
inline constexpr uint32_t kInstanceCustomIndex = 12;  // low 24 bits; mask in the high 8
inline constexpr uint32_t kInstanceSbtOffset = 13;    // low 24 bits; flags in the high 8

}  // namespace serlayer::dispatch_info
