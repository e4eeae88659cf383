// Types (and the colour difference) the dense stages share. Disparities follow one convention for
// both views of a rectified pair whose second camera is to the right of the first: a point at
// column x of the left image is at x − d_left of the right image, and a point at column x of the
// right image is at x + d_right of the left image (both ≥ 0 for scenes in front of the rig).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <limits>

#include "stereocast/image.h"

namespace stereocast::encoder_internal {

// Grey levels, one channel.
using GreyImage = Plane<std::uint8_t>;
// Sub-pixel disparities; NaN where the disparity is not (yet) known.
using DisparityMap = Plane<float>;

inline constexpr float kInvalidDisparity = std::numeric_limits<float>::quiet_NaN();

// An inclusive integer range of candidate disparities.
struct DisparityRange {
  int min = 0, max = 0;
  int count() const { return max - min + 1; }
};

struct PairDisparities {
  DisparityMap left, right;
};

// How far apart two RGB pixels are, as the dense stages' colour checks measure it: the mean
// absolute difference over the three channels, in grey levels.
inline double mean_abs_rgb_difference(const std::uint8_t* a, const std::uint8_t* b) {
  return (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2])) / 3.0;
}

}  // namespace stereocast::encoder_internal
