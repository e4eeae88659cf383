// The backward fetch's texture reads without gathers, for x86-64-v4 CPUs with AVX-512 VBMI
// (fetch_window.cpp): sixteen located pixels at a time whose taps lie in one window of the
// texture. Internal to fetch_backward_fast.cpp, which falls back to the gathers and the
// per-pixel loop for the pixels left.
#pragma once

#include <cstdint>

#include "row_kernels.h"

namespace stereocast::detail::fast {

// True when this build has the kernel and the CPU runs it.
bool fetch_window_available();

// Adds, for every pixel of the row that `seen` marks and whose taps lie in a window the
// kernel reads (the pixels of its group of sixteen within 17 columns, bilinearly 19, and one
// row of the others), the texture's weighted colour to `sums`, in the arithmetic of the
// per-pixel loop (Taps, sample_bicubic, sample_bilinear and RowSums::add); clears their `seen`.
void accumulate_windowed(const Image& texture, bool bicubic, std::int32_t* seen, const float* u,
                         const float* v, float weight, int n, const RowSums& sums);

}  // namespace stereocast::detail::fast
