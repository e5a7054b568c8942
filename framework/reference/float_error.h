// Float32 rounding-error constants used by every error bound of the reference model (ERROR_ANALYSIS.md).
#pragma once

namespace ser {

// Unit roundoff of IEEE binary32 with round-to-nearest: |fl(x op y) - (x op y)| <= u |x op y|.
inline constexpr double kFloatUnitRoundoff = 0x1p-24;

// Higham's gamma_n = n u / (1 - n u) (Accuracy and Stability of Numerical Algorithms, 2nd ed., Lemma 3.1):
// a value produced by n roundings, in any order, with or without fused multiply-add, has relative error at
// most gamma_n. Bounds written with it therefore hold whatever order an implementation evaluates a sum in.
// The smallest normal binary32 value, 2^-126: with flush-to-zero (which Vulkan allows unless the shader
// asks for denormal preservation) a result below it may become 0, an absolute error below this.
inline constexpr double kFloatMinNormal = 0x1p-126;

constexpr double floatGamma(int n) { return n * kFloatUnitRoundoff / (1.0 - n * kFloatUnitRoundoff); }

}  // namespace ser
