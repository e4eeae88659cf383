// The row loops of the dense stage: the census distances of the cost volume's rows and of
// the band search's (band_refinement.h), and the joint bilateral mean's window offsets
// (edge_aware_smoothing.h). One table per CPU level (stereocast/cpu_level.h), filled as dav1d
// fills its DSP tables: each loop is written once and compiled per level, the table for the
// level in use chosen at run time. The census distance is a population count, which the
// baseline x86-64 level has no instruction for (a library call per distance); x86-64-v3 and
// above count in one instruction. The bilateral mean runs the window one offset at a time
// along a row, so that the loop vectorises, where the definition visits each pixel's window
// in turn. plain_dense_row_kernels() holds the baseline copies, which test_encoder's
// DenseRows checks every level against, bit for bit.
#pragma once

#include <cstdint>

namespace stereocast::encoder_internal {

struct DenseRowKernels {
  // out[x·count + k] = the census distance of left[x] and right[x − (min + k)], or
  // kOutsideCost where x − (min + k) leaves [0, w): one row of census_cost_volume.
  void (*volume_row)(const std::uint64_t* left, const std::uint64_t* right, int w, int min,
                     int count, std::uint8_t* out);
  // out[x] = the census distance of own[x] and match[x + step·(base[x] + k)], or
  // kOutsideCost where that leaves [0, w): one offset of refine_in_band's search.
  void (*band_row)(const std::uint64_t* own, const std::uint64_t* match, const int* base, int step,
                   int k, int w, std::uint8_t* out);
  // For x in [0, n): where the neighbour's disparity nd[x] lies within `within` of the
  // centre's d[x], adds weight · nd[x] to sum[x] and the weight to total[x], the weight being
  // colour_weight[|Δr| + |Δg| + |Δb|] · spatial_weight (in float, then widened), the
  // centre's colour channels c0, c1, c2 and the neighbour's n0, n1, n2 (planar rows). The
  // sums are in double, each term added in the order the caller's offsets come.
  void (*bilateral_offset_row)(const float* d, const float* nd, const std::uint8_t* c0,
                               const std::uint8_t* c1, const std::uint8_t* c2,
                               const std::uint8_t* n0, const std::uint8_t* n1,
                               const std::uint8_t* n2, const float* colour_weight,
                               float spatial_weight, float within, int n, double* sum,
                               double* total);
};

// The table for cpu_level(): look it up once per image.
const DenseRowKernels& dense_row_kernels();
// The baseline copies.
const DenseRowKernels& plain_dense_row_kernels();

}  // namespace stereocast::encoder_internal
