#pragma once
// Four floats in one SSE register, through GCC/Clang vector extensions:
// portable SIMD with nothing past the x86-64 baseline (SSE2) and no
// intrinsics headers. Lane-wise +, -, *, / and comparisons are the scalar
// IEEE operations, so four lanes give bit for bit what four scalar
// evaluations of the same expression give.
#include <cmath>

namespace deflect {

using Float4 = float __attribute__((vector_size(16)));
using Int4 = int __attribute__((vector_size(16)));

// Lane-wise square root (correctly rounded, like std::sqrt).
inline Float4 sqrt4(Float4 x) {
#if defined(__SSE__)
  return __builtin_ia32_sqrtps(x);
#else
  return Float4{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3])};
#endif
}

// Lane-wise where(mask, a, b): a where the comparison's lane is set, else b.
inline Float4 select4(Int4 mask, Float4 a, Float4 b) { return mask ? a : b; }

}  // namespace deflect
