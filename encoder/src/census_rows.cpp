#include "census_rows.h"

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

CensusRowKernels make_table(CpuLevel level) {
  CensusRowKernels table{};
  STEREOCAST_FILL_ROW_KERNEL(table, volume_row, level);
  STEREOCAST_FILL_ROW_KERNEL(table, band_row, level);
  return table;
}

}  // namespace

const CensusRowKernels& census_row_kernels() {
  return detail::table_at_level<CensusRowKernels, make_table>();
}

const CensusRowKernels& plain_census_row_kernels() {
  static const CensusRowKernels table = make_table(CpuLevel::kBaseline);
  return table;
}

}  // namespace stereocast::encoder_internal
