#include "resample.h"

#include <algorithm>
#include <cmath>

namespace stereocast::detail {
namespace {

// The four Keys weights for taps at offsets −1, 0, 1, 2 from floor(t), t ∈ [0, 1).
std::array<float, 4> keys_weights(double t) {
  constexpr double a = -0.5;
  const auto near = [](double s) { return ((a + 2) * s - (a + 3)) * s * s + 1; };  // |s| ≤ 1
  const auto far = [](double s) {
    return ((a * s - 5 * a) * s + 8 * a) * s - 4 * a;
  };  // 1 < |s| < 2
  return {float(far(1 + t)), float(near(t)), float(near(1 - t)), float(far(2 - t))};
}

int clamp_index(int i, int n) { return std::clamp(i, 0, n - 1); }

}  // namespace

std::array<float, 3> sample_bicubic(const Image& texture, double u, double v) {
  const int W = texture.width(), H = texture.height();
  const double fu = std::floor(u), fv = std::floor(v);
  const int x0 = int(fu), y0 = int(fv);
  const std::array<float, 4> wx = keys_weights(u - fu), wy = keys_weights(v - fv);
  std::array<int, 4> xs;
  for (int i = 0; i < 4; ++i) xs[i] = 3 * clamp_index(x0 - 1 + i, W);
  std::array<float, 3> rgb{0, 0, 0};
  for (int j = 0; j < 4; ++j) {
    const std::uint8_t* row = texture.row(clamp_index(y0 - 1 + j, H));
    std::array<float, 3> across{0, 0, 0};
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c) across[c] += wx[i] * row[xs[i] + c];
    for (int c = 0; c < 3; ++c) rgb[c] += wy[j] * across[c];
  }
  return rgb;
}

std::array<float, 3> sample_bilinear(const Image& texture, double u, double v) {
  const int W = texture.width(), H = texture.height();
  const double fu = std::floor(u), fv = std::floor(v);
  const float tx = float(u - fu), ty = float(v - fv);
  const int x0 = clamp_index(int(fu), W), x1 = clamp_index(int(fu) + 1, W);
  const int y0 = clamp_index(int(fv), H), y1 = clamp_index(int(fv) + 1, H);
  std::array<float, 3> rgb;
  for (int c = 0; c < 3; ++c) {
    const float top = (1 - tx) * texture.at(x0, y0, c) + tx * texture.at(x1, y0, c);
    const float bottom = (1 - tx) * texture.at(x0, y1, c) + tx * texture.at(x1, y1, c);
    rgb[c] = (1 - ty) * top + ty * bottom;
  }
  return rgb;
}

}  // namespace stereocast::detail
