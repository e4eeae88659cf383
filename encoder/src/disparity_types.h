// Types the dense stages share. Disparities follow one convention for both views of a
// rectified pair whose second camera is to the right of the first: a point at column x of
// the left image is at x − d_left of the right image, and a point at column x of the right
// image is at x + d_right of the left image (both ≥ 0 for scenes in front of the rig).
#pragma once

#include <cstdint>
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

}  // namespace stereocast::encoder_internal
