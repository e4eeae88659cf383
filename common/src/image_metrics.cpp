#include "stereocast/image_metrics.h"

#include <cassert>
#include <cmath>

namespace stereocast {

double psnr(const Image& a, const Image& b, const Mask& mask) {
  assert(a.same_size(b) && a.channels() == b.channels());
  assert(mask.empty() || mask.same_size(a));
  const int channels = a.channels();
  double sse = 0;
  double samples = 0;
  for (std::size_t p = 0; p < a.size() / std::size_t(channels); ++p) {
    if (!mask.empty() && !mask.data()[p]) continue;
    for (int c = 0; c < channels; ++c) {
      const double d = double(a.data()[p * channels + c]) - double(b.data()[p * channels + c]);
      sse += d * d;
    }
    samples += channels;
  }
  if (sse == 0) return 99.0;
  return 10 * std::log10(255.0 * 255.0 * samples / sse);
}

}  // namespace stereocast
