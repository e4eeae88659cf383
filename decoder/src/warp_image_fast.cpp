// The fast kernels' deferred clear of a WarpedImage.
#include <cstring>

#include "warp_rows_fast.h"

namespace stereocast::detail::fast {

void prepare_holes_only(WarpedImage& out, int width, int height) {
  if (out.colour.width() != width || out.colour.height() != height) {
    out.colour = Image(width, height, 3);
    out.delta = DeltaMap(width, height);
    out.holes = Mask(width, height);
  }
  out.holes.fill(1);
}

// Invariant: every pixel whose hole flag is still 1 gets reset()'s colour 0 and δ' NaN;
// covered pixels are not touched. Eight flags are tested at a time: covered runs are long.
void clear_uncovered(WarpedImage& out) {
  const std::size_t count = out.holes.size();
  const std::uint8_t* holes = out.holes.data();
  std::uint8_t* colour = out.colour.data();
  float* delta = out.delta.data();
  std::size_t i = 0;
  for (; i + 8 <= count; i += 8) {
    std::uint64_t eight;
    std::memcpy(&eight, holes + i, sizeof eight);
    if (eight == 0) continue;
    for (std::size_t k = i; k < i + 8; ++k)
      if (holes[k]) {
        std::memset(colour + 3 * k, 0, 3);
        delta[k] = kUnknownDelta;
      }
  }
  for (; i < count; ++i)
    if (holes[i]) {
      std::memset(colour + 3 * i, 0, 3);
      delta[i] = kUnknownDelta;
    }
}

}  // namespace stereocast::detail::fast
