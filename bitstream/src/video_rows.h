// The row loops of the video profile's way back (spec §13.5, §13.6): a picture's rows to RGB
// texture rows and to δ rows. One table per CPU level (stereocast/cpu_level.h), filled as
// dav1d fills its DSP tables: each loop is written once and compiled per level, and the table
// for the level in use is chosen at run time. plain_video_row_kernels() holds the definitions,
// one pixel at a time in the spec's words, which test_bitstream_video checks every level's
// rows against, bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>

#include "stereocast/cpu_level.h"

namespace stereocast::bitstream_internal {

struct VideoRowKernels {
  // One RGB row of w pixels (3·w bytes) from its luma row and the two chroma rows it
  // interpolates, k (weight 3/4) and n (1/4), of cw samples (w <= 2·cw). `scratch` holds
  // texture_row_scratch(cw, w) ints.
  void (*texture_row)(const std::uint16_t* luma, const std::uint16_t* cb_k,
                      const std::uint16_t* cb_n, const std::uint16_t* cr_k,
                      const std::uint16_t* cr_n, int cw, int w, std::int32_t* scratch,
                      std::uint8_t* rgb);
  // One δ row of n samples: table[code] (the code's δ, 1024 entries), or kUnknownDelta where
  // the mask's bit `first` + x (spec §7.1's bit order) is set. Returns how many were.
  std::uint32_t (*delta_row)(const std::uint16_t* codes, const std::uint8_t* mask,
                             std::size_t first, int n, const float* table, float* out);
};

inline std::size_t texture_row_scratch(int cw, int w) {
  return 6 * static_cast<std::size_t>(cw) + static_cast<std::size_t>(w);
}

// The table for cpu_level(): look it up once per picture.
const VideoRowKernels& video_row_kernels();
// The definitions.
const VideoRowKernels& plain_video_row_kernels();

}  // namespace stereocast::bitstream_internal
