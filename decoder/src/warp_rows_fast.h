// Shared pieces of the fast kernels: per-thread row buffers, the arithmetic the plain
// kernels use written so that a row of samples vectorises.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "stereocast/cpu_level.h"
#include "warp_kernels.h"

namespace stereocast::detail::fast {

// The row loops are written for the auto-vectoriser: one element width from the δ load to
// the result (float with int32, or double), selects instead of branches (`&`, not `&&`), and
// integers only where a result is converted for the painting loop. The kernel files are
// compiled with -fno-trapping-math, which lets the compiler evaluate both sides of a select,
// and -ffp-contract=off, so that no multiply-add is fused: a kernel that shares its
// arithmetic with its plain twin (points) stays bit-identical to it on every CPU.

// Each row loop is written once, as NAME_body (always inlined), and compiled again for each
// CPU level (stereocast/cpu_level.h) into the one table of row kernels (row_kernels.h), whose
// copy for cpu_level() the kernels use. The level copies differ only in instructions:
// -ffp-contract=off keeps their arithmetic the same. (The higher levels also vectorise
// std::floor, roundps / vrndscaleps; the baseline SSE2 copy calls it per element.)
using ::stereocast::best_cpu_level;
using ::stereocast::cpu_level;
using ::stereocast::cpu_level_name;
using ::stereocast::CpuLevel;
using ::stereocast::force_cpu_level;
using ::stereocast::parse_cpu_level;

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
