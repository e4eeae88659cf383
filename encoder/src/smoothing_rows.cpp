#include "smoothing_rows.h"

#include <cmath>

#include "stereocast/cpu_level.h"

namespace stereocast::encoder_internal {
namespace {

inline int absolute_difference(std::uint8_t a, std::uint8_t b) { return a > b ? a - b : b - a; }

STEREOCAST_ROW_BODY
void bilateral_offset_row_body(const float* __restrict d, const float* __restrict nd,
                               const std::uint8_t* __restrict c0, const std::uint8_t* __restrict c1,
                               const std::uint8_t* __restrict c2, const std::uint8_t* __restrict n0,
                               const std::uint8_t* __restrict n1, const std::uint8_t* __restrict n2,
                               const float* __restrict colour_weight, float spatial_weight,
                               float within, int n, double* __restrict sum,
                               double* __restrict total) {
  STEREOCAST_ROW_LOOP_IVDEP
  for (int x = 0; x < n; ++x) {
    const int colour = absolute_difference(n0[x], c0[x]) + absolute_difference(n1[x], c1[x]) +
                       absolute_difference(n2[x], c2[x]);
    const float weight = colour_weight[colour] * spatial_weight;
    // Adding a zero weight and term leaves both sums as they were (every disparity is finite).
    const double kept = std::abs(nd[x] - d[x]) > within ? 0.0 : double(weight);
    sum[x] += kept * double(nd[x]);
    total[x] += kept;
  }
}

SmoothingRowKernels make_table(CpuLevel level) {
  SmoothingRowKernels table{};
  STEREOCAST_FILL_ROW_KERNEL(table, bilateral_offset_row, level);
  return table;
}

}  // namespace

const SmoothingRowKernels& smoothing_row_kernels() {
  return detail::table_at_level<SmoothingRowKernels, make_table>();
}

const SmoothingRowKernels& plain_smoothing_row_kernels() {
  static const SmoothingRowKernels table = make_table(CpuLevel::kBaseline);
  return table;
}

}  // namespace stereocast::encoder_internal
