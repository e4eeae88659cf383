// Shared pieces of the fast kernels: per-thread row buffers, the arithmetic the plain
// kernels use written so that a row of samples vectorises.
#pragma once

#include <cfloat>
#include <cstdint>
#include <vector>

#include "warp_kernels.h"

namespace stereocast::detail::fast {

// The row loops below are written for the auto-vectoriser: one element type (double) from
// the δ load to the stored result, selects instead of branches (`&`, not `&&`), and no
// conversion to int inside the loop (SSE2 and AVX2 have no double→int32 vector conversion
// that GCC uses there); integer-valued doubles are exact up to 2^53. The fast kernel files
// are compiled with -fno-trapping-math, which lets the compiler evaluate both sides of a
// select, and -ffp-contract=off, so that no multiply-add is fused and every value stays
// bit-identical to the plain kernels'.

// On x86-64 Linux the row loops are also built for AVX2 and picked when the CPU has it.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define STEREOCAST_ROW_LOOP \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define STEREOCAST_ROW_LOOP
#endif

// is_known_delta (finite and >= 0) for a δ widened to double: NaN fails both tests, +inf
// the second.
inline bool known_delta(double d) { return (d >= 0) & (d <= FLT_MAX); }

// std::floor for |t| < 2^51: round to nearest through the 2^52 + 2^51 trick, then step down
// when that rounded up. Exact, and it vectorises without SSE4.1's roundpd.
inline double floor_exact(double t) {
  const double nearest = (t + 0x1.8p52) - 0x1.8p52;
  return nearest > t ? nearest - 1.0 : nearest;
}

// t clamped to [lo, hi]; NaN gives lo. Used before floor_exact where every value outside
// [lo, hi] leads to the same clipped result as lo or hi would.
inline double clamp_to(double t, double lo, double hi) {
  const double at_least_lo = t >= lo ? t : lo;
  return at_least_lo <= hi ? at_least_lo : hi;
}

// The pixel centres p with p in (c − half, c + half], clipped to [0, n − 1]: plain's
// covered_range without branches, as integer-valued doubles. lo > hi when empty (or NaN).
// Clamping c ± half to [−2, n + 1] first changes no clipped result.
inline void covered_span(double c, double half, double n, double& lo, double& hi) {
  const bool touches = (c - half < n - 0.5) & (c + half >= -0.5);
  const double l = floor_exact(clamp_to(c - half, -2.0, n + 1.0)) + 1.0;
  const double h = floor_exact(clamp_to(c + half, -2.0, n + 1.0));
  lo = touches ? (l > 0 ? l : 0.0) : 1.0;
  hi = touches ? (h < n - 1 ? h : n - 1) : 0.0;
}

// Scratch that lives as long as its thread: sized on first use, never freed per frame.
template <typename T>
T* thread_buffer(std::vector<T>& buffer, int size) {
  if (static_cast<int>(buffer.size()) < size) buffer.resize(static_cast<std::size_t>(size));
  return buffer.data();
}

}  // namespace stereocast::detail::fast
