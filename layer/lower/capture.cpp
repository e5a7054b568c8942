#include "layer/lower/context.h"
namespace serlayer {
std::vector<uint32_t> captureClosestHit(const LoweringOptions&) { return {}; }
}
