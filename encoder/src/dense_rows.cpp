#include "dense_rows.h"

#include <cmath>

#include "census_cost.h"
#include "stereocast/cpu_level.h"

namespace stereocast::encoder_internal {
namespace {

STEREOCAST_ROW_BODY
void volume_row_body(const std::uint64_t* left, const std::uint64_t* right, int w, int min,
                     int count, std::uint8_t* out) {
  for (int x = 0; x < w; ++x, out += count) {
    for (int k = 0; k < count; ++k) {
      const int xr = x - (min + k);
      out[k] = (xr >= 0 && xr < w) ? census_distance(left[x], right[xr]) : kOutsideCost;
    }
  }
}

STEREOCAST_ROW_BODY
void band_row_body(const std::uint64_t* own, const std::uint64_t* match, const int* base, int step,
                   int k, int w, std::uint8_t* out) {
  for (int x = 0; x < w; ++x) {
    const int xo = x + step * (base[x] + k);
    out[x] = (xo >= 0 && xo < w) ? census_distance(own[x], match[xo]) : kOutsideCost;
  }
}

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

DenseRowKernels table_for(CpuLevel level) {
  DenseRowKernels table{};
  STEREOCAST_FILL_ROW_KERNEL(table, volume_row, level);
  STEREOCAST_FILL_ROW_KERNEL(table, band_row, level);
  STEREOCAST_FILL_ROW_KERNEL(table, bilateral_offset_row, level);
  return table;
}

}  // namespace

const DenseRowKernels& dense_row_kernels() {
  return detail::table_at_level<DenseRowKernels, table_for>();
}

const DenseRowKernels& plain_dense_row_kernels() {
  static const DenseRowKernels table = table_for(CpuLevel::kBaseline);
  return table;
}

}  // namespace stereocast::encoder_internal
