// From aggregated costs to disparities for both views, and the checks on them.
#pragma once

#include <algorithm>
#include <type_traits>

#include "sgm.h"

namespace stereocast::encoder_internal {

// Left: the candidate with the least S at each pixel; right: the least S(x + d, y, d) over
// the candidates whose left pixel is inside the image (Hirschmüller's right view from the
// left volume). Both refined by the parabola through the minimum and its neighbours
// (offset clamped to ±0.5). Ties go to the smaller disparity.
PairDisparities select_disparities(const AggregatedCost& cost, int threads);

// Sub-pixel offset of the minimum of a parabola through (−1, before), (0, at), (1, after),
// in [−0.5, 0.5]; 0 where the three do not bound a minimum. Integer costs (the aggregated
// volumes) are divided in float, real ones (support-weight costs) in double.
template <typename Cost>
float parabola_offset(Cost before, Cost at, Cost after) {
  const Cost curvature = before - 2 * at + after;
  if (!(curvature > 0)) return 0.0f;
  if constexpr (std::is_integral_v<Cost>) {
    const float offset = static_cast<float>(before - after) / static_cast<float>(2 * curvature);
    return offset < -0.5f ? -0.5f : (offset > 0.5f ? 0.5f : offset);
  } else {
    return static_cast<float>(
        std::clamp(static_cast<double>(before - after) / (2.0 * curvature), -0.5, 0.5));
  }
}

// Marks as invalid (NaN) every disparity whose counterpart in the other view disagrees by
// more than `tolerance` px, or whose match falls outside the other image. Returns the
// number of pixels invalidated in the left and right maps together.
long left_right_check(PairDisparities& disparities, float tolerance);

}  // namespace stereocast::encoder_internal
