// Quality measures the tests and benchmarks share.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "stereocast/image.h"

namespace stereocast::testing {

struct MaskedError {
  double psnr_db = 0;   // over the counted pixels, 8-bit peak
  long counted = 0;     // pixels in the mask that were compared
  long uncovered = 0;   // pixels in the mask that the warp left as holes
};

// PSNR of `test` against `truth` over the pixels where `mask` is 1 and `holes` is 0; the
// masked pixels that are holes are counted apart, so a bound can be set on each.
inline MaskedError masked_psnr(const Image& test, const Image& truth, const Mask& mask,
                               const Mask& holes) {
  MaskedError e;
  double sse = 0;
  for (int y = 0; y < truth.height(); ++y) {
    for (int x = 0; x < truth.width(); ++x) {
      if (!mask.at(x, y)) continue;
      if (holes.at(x, y)) {
        ++e.uncovered;
        continue;
      }
      ++e.counted;
      for (int c = 0; c < 3; ++c) {
        const double d = double(test.at(x, y, c)) - double(truth.at(x, y, c));
        sse += d * d;
      }
    }
  }
  const double mse = e.counted ? sse / (3.0 * double(e.counted)) : 0;
  e.psnr_db = mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
  return e;
}

inline double fraction_set(const Mask& mask) {
  long n = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) n += mask.data()[i] != 0;
  return mask.empty() ? 0 : double(n) / double(mask.size());
}

}  // namespace stereocast::testing
