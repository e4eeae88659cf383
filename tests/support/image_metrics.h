// Quality measures the tests share, on top of stereocast::psnr.
#pragma once

#include "stereocast/image.h"
#include "stereocast/image_metrics.h"

namespace stereocast::testing {

struct MaskedError {
  double psnr_db = 0;  // over the counted pixels, 8-bit peak (99 dB when identical)
  long counted = 0;    // pixels in the mask that were compared
  long uncovered = 0;  // pixels in the mask that the warp left as holes
};

// PSNR of `test` against `truth` over the pixels where `mask` is 1 and `holes` is 0; the
// masked pixels that are holes are counted apart, so a bound can be set on each.
inline MaskedError masked_psnr(const Image& test, const Image& truth, const Mask& mask,
                               const Mask& holes) {
  MaskedError e;
  Mask compared(mask.width(), mask.height(), 1, 0);
  for (std::size_t p = 0; p < mask.size(); ++p) {
    if (!mask.data()[p]) continue;
    if (holes.data()[p]) {
      ++e.uncovered;
      continue;
    }
    ++e.counted;
    compared.data()[p] = 1;
  }
  e.psnr_db = psnr(test, truth, compared);
  return e;
}

}  // namespace stereocast::testing
