// Image quality measures used by the evaluations, the report and the tests.
#pragma once

#include "stereocast/image.h"

namespace stereocast {

// PSNR in dB (8-bit peak) between two images of equal size and channel count, over the
// pixels where `mask` is non-zero (every pixel when `mask` is empty). 99 dB when identical.
double psnr(const Image& a, const Image& b, const Mask& mask = {});

}  // namespace stereocast
