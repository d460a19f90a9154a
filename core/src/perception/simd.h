#pragma once
// Internal 8-lane vectors (GCC vector extensions, which clang has too) for the per-pixel kernels of the organized
// backend. The default x86-64 build lowers them to pairs of SSE registers; functions marked
// PUSHGRASP_CLONES also get an AVX2 clone chosen at load time (GCC target_clones). Both compute
// the same floats: the same operations in the same order, no FMA contraction.
#include <cstdint>
#include <cstring>

#include "pushgrasp/core/types.h"

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && \
    !defined(PUSHGRASP_NO_SIMD_CLONES)
#define PUSHGRASP_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define PUSHGRASP_CLONES
#endif

namespace pushgrasp::detail {

using V8 = float __attribute__((vector_size(32)));
using I8 = std::int32_t __attribute__((vector_size(32)));
using B8 = std::int8_t __attribute__((vector_size(8)));
constexpr int kLanes = 8;

inline V8 Load(const float* p) {
  V8 v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
inline void Store(float* p, V8 v) { std::memcpy(p, &v, sizeof(v)); }
inline V8 Splat(float x) { return V8{x, x, x, x, x, x, x, x}; }

/// 8 lane masks (-1 / 0) as 8 bytes (nonzero / 0) at p.
inline void StoreMask(std::uint8_t* p, I8 mask) {
  const B8 b = __builtin_convertvector(mask, B8);
  std::memcpy(p, &b, sizeof(b));
}
/// 8 bytes at p as lane masks (-1 where nonzero).
inline I8 LoadMask(const std::uint8_t* p) {
  B8 b;
  std::memcpy(&b, p, sizeof(b));
  return __builtin_convertvector(b, I8) != I8{};
}

/// Points p[0..7] as x, y and z lanes.
inline void Deinterleave(const Eigen::Vector3f* p, V8* x, V8* y, V8* z) {
  const float* f = p->data();
  const V8 a = Load(f), b = Load(f + 8), c = Load(f + 16);
#if defined(__clang__)
  // clang has no __builtin_shuffle; the same lane picks with constant indices.
  *x = __builtin_shufflevector(__builtin_shufflevector(a, b, 0, 3, 6, 9, 12, 15, 0, 0), c, 0, 1,
                               2, 3, 4, 5, 10, 13);
  *y = __builtin_shufflevector(__builtin_shufflevector(a, b, 1, 4, 7, 10, 13, 0, 0, 0), c, 0, 1,
                               2, 3, 4, 8, 11, 14);
  *z = __builtin_shufflevector(__builtin_shufflevector(a, b, 2, 5, 8, 11, 14, 0, 0, 0), c, 0, 1,
                               2, 3, 4, 9, 12, 15);
#else
  *x = __builtin_shuffle(__builtin_shuffle(a, b, I8{0, 3, 6, 9, 12, 15, 0, 0}), c,
                         I8{0, 1, 2, 3, 4, 5, 10, 13});
  *y = __builtin_shuffle(__builtin_shuffle(a, b, I8{1, 4, 7, 10, 13, 0, 0, 0}), c,
                         I8{0, 1, 2, 3, 4, 8, 11, 14});
  *z = __builtin_shuffle(__builtin_shuffle(a, b, I8{2, 5, 8, 11, 14, 0, 0, 0}), c,
                         I8{0, 1, 2, 3, 4, 9, 12, 15});
#endif
}

/// Whether the CPU runs the AVX2 clones. Where it does not, GCC lowers the 8-lane code of the
/// default clone to slow scalar sequences; callers with a scalar loop at hand use that instead.
inline bool HasAvx2() {
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && \
    !defined(PUSHGRASP_NO_SIMD_CLONES)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
#else
  return false;
#endif
}

/// Lanes whose value is finite (x - x is 0 for finite x, NaN otherwise).
inline I8 Finite(V8 x) { return (x - x) == Splat(0.0f); }

}  // namespace pushgrasp::detail
