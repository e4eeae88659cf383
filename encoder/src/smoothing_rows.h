// The row loop of the joint bilateral mean (edge_aware_smoothing.h): one window offset of one
// row at a time, so that the loop runs along the row and vectorises, where the definition
// visits each pixel's window in turn. One table per CPU level (stereocast/cpu_level.h), filled
// as dav1d fills its DSP tables; plain_smoothing_row_kernels() holds the baseline copy, which
// test_encoder's SmoothingRows checks every level against, bit for bit.
#pragma once

#include <cstdint>

namespace stereocast::encoder_internal {

struct SmoothingRowKernels {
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
const SmoothingRowKernels& smoothing_row_kernels();
// The baseline copy.
const SmoothingRowKernels& plain_smoothing_row_kernels();

}  // namespace stereocast::encoder_internal
