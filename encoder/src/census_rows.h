// The census distance rows of the dense stage: the cost volume's rows and the band search's
// (band_refinement.h). One table per CPU level (stereocast/cpu_level.h), filled as dav1d
// fills its DSP tables: each loop is written once and compiled per level, the table for the
// level in use chosen at run time. The distance is a population count, which the baseline
// x86-64 level has no instruction for (a library call per distance); x86-64-v3 and above
// count in one instruction. plain_census_row_kernels() holds the baseline copies, which
// test_census_rows checks every level against, bit for bit.
#pragma once

#include <cstdint>

namespace stereocast::encoder_internal {

struct CensusRowKernels {
  // out[x·count + k] = the census distance of left[x] and right[x − (min + k)], or
  // kOutsideCost where x − (min + k) leaves [0, w): one row of census_cost_volume.
  void (*volume_row)(const std::uint64_t* left, const std::uint64_t* right, int w, int min,
                     int count, std::uint8_t* out);
  // out[x] = the census distance of own[x] and match[x + step·(base[x] + k)], or
  // kOutsideCost where that leaves [0, w): one offset of refine_in_band's search.
  void (*band_row)(const std::uint64_t* own, const std::uint64_t* match, const int* base, int step,
                   int k, int w, std::uint8_t* out);
};

// The table for cpu_level(): look it up once per image.
const CensusRowKernels& census_row_kernels();
// The baseline copies.
const CensusRowKernels& plain_census_row_kernels();

}  // namespace stereocast::encoder_internal
