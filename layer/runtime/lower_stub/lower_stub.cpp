// TEMPORARY, until lower/ provides its library: detects SER modules (the capability) and refuses them;
// everything else passes through. Delete once the lowering links.
#include "lower/lower.h"

namespace serlayer {

namespace {
bool declaresSer(const std::vector<uint32_t>& w) {
  constexpr uint32_t kOpCapability = 17, kCapEXT = 5388, kCapNV = 5383;
  for (size_t i = 5; i < w.size();) {
    const uint32_t count = w[i] >> 16, op = w[i] & 0xFFFF;
    if (count == 0) break;
    if (op == kOpCapability && i + 1 < w.size() && (w[i + 1] == kCapEXT || w[i + 1] == kCapNV)) return true;
    i += count;
  }
  return false;
}
}  // namespace

PipelineLowering lowerPipeline(const std::vector<StageIn>& stages, const LoweringOptions&) {
  PipelineLowering out;
  for (const StageIn& s : stages)
    if (declaresSer(s.spirv)) throw LoweringError("SER lowering is not built into this layer yet (stub)");
  return out;
}

std::vector<uint32_t> captureClosestHit(const LoweringOptions&) {
  throw LoweringError("SER lowering is not built into this layer yet (stub)");
}

}  // namespace serlayer
