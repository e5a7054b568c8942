// What a scene's acceleration structures are built from (BLAS geometry and instances), as one 64-bit
// digest of its bytes: the key under which a session builds them once. Bitwise, so NaN and -0 coordinates
// of the extreme scenes compare as themselves.
#pragma once

#include <cstdint>

#include "framework/scene/scene.h"

namespace ser {

uint64_t accelDigest(const Scene& scene);

}  // namespace ser
