// Shared pieces of the fast kernels: per-thread row buffers, the arithmetic the plain
// kernels use written so that a row of samples vectorises.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "warp_kernels.h"

namespace stereocast::detail::fast {

// The row loops are written for the auto-vectoriser: one element width from the δ load to
// the result (float with int32, or double), selects instead of branches (`&`, not `&&`), and
// integers only where a result is converted for the painting loop. The kernel files are
// compiled with -fno-trapping-math, which lets the compiler evaluate both sides of a select,
// and -ffp-contract=off, so that no multiply-add is fused: a kernel that shares its
// arithmetic with its plain twin (points) stays bit-identical to it on every CPU.

// Each row loop is written once, as NAME_body (always inlined), and compiled again for each
// x86-64 level (x86-64-v3: AVX2 and FMA; x86-64-v4: AVX-512) into the one table of row kernels
// (row_kernels.h), whose copy for cpu_level() the kernels use: the CPU's best level, chosen once
// at run time from its features, or a lower one forced by tests (every level this CPU can run
// is tested against the plain kernels) and by STEREOCAST_CPU_LEVEL. The level copies differ
// only in instructions: -ffp-contract=off keeps their arithmetic the same. (The higher levels
// also vectorise std::floor, roundps / vrndscaleps; the baseline SSE2 copy calls it per
// element.)
enum class CpuLevel : int { kBaseline = 0, kX86_64_v3 = 1, kX86_64_v4 = 2 };

// What this CPU runs (kBaseline where the levels are not built: other CPUs and compilers).
CpuLevel best_cpu_level();
// The level the row kernels use: best_cpu_level(), or the one forced (never above the best).
CpuLevel cpu_level();
// Forces a level for what follows (nothing: back to the best). Read by every warp, so tests
// switch levels between warps; not meant to change while kernels run on other threads.
void force_cpu_level(std::optional<CpuLevel> level);
const char* cpu_level_name(CpuLevel level);
// "baseline", "x86-64-v3" or "x86-64-v4"; anything else is nothing.
std::optional<CpuLevel> parse_cpu_level(std::string_view name);

// The body of a row kernel: one definition, inlined into each level's copy.
#define STEREOCAST_ROW_BODY [[gnu::always_inline]] inline
// Before a row kernel's loop. Inlined into its level copies, the body's __restrict pointers
// no longer tell GCC that its arrays do not overlap, and with many outputs it then gives up
// vectorising; this states it again: no iteration depends on another's stores.
#if defined(__GNUC__) && !defined(__clang__)
#define STEREOCAST_ROW_LOOP_IVDEP _Pragma("GCC ivdep")
#else
#define STEREOCAST_ROW_LOOP_IVDEP
#endif

// t clamped to [lo, hi]; NaN gives lo. Used before std::floor where every value outside
// [lo, hi] leads to the same clipped result as lo or hi would, and keeps the conversion to
// int32 in range.
inline float clamp_to(float t, float lo, float hi) {
  const float at_least_lo = t >= lo ? t : lo;
  return at_least_lo <= hi ? at_least_lo : hi;
}

// The pixel centres p with p in (c − half, c + half], clipped to [0, n − 1]: plain's
// covered_range without branches; lo > hi when empty (or NaN). Clamping c ± half to
// [−2, n + 1] first changes no clipped result and maps NaN to −2. plain's first test (the
// span touches [−0.5, n − 0.5]) needs no evaluation here: where c − half >= n − 0.5,
// lo = floor(c − half) + 1 >= n > hi, and where c + half < −0.5, hi <= −1 < lo, with c ± half
// rounded once and used by both forms.
inline void covered_span(float c, float half, int n, std::int32_t& lo, std::int32_t& hi) {
  const float top = float(n) + 1.0f;
  const std::int32_t l = std::int32_t(std::floor(clamp_to(c - half, -2.0f, top))) + 1;
  const std::int32_t h = std::int32_t(std::floor(clamp_to(c + half, -2.0f, top)));
  lo = l > 0 ? l : 0;
  hi = h < n - 1 ? h : n - 1;
}

// Scratch that lives as long as its thread: sized on first use, never freed per frame.
template <typename T>
T* thread_buffer(std::vector<T>& buffer, int size) {
  if (static_cast<int>(buffer.size()) < size) buffer.resize(static_cast<std::size_t>(size));
  return buffer.data();
}

// After painting into holes only: a pixel painted is marked 2 while the warp runs (still
// open to its later samples, as painter's order needs); this turns the 2s to 0 (covered).
void finish_hole_painting(WarpedImage& out);

}  // namespace stereocast::detail::fast
