#include "disparity_selection.h"

#include <cmath>

#include "parallel_rows.h"
#include "stereo_side.h"

namespace stereocast::encoder_internal {

namespace {

void select_left_row(const AggregatedCost& cost, int y, float* out) {
  const int n = cost.range.count();
  for (int x = 0; x < cost.width; ++x) {
    const std::size_t base = cost.offset(x, y);
    int best = 0, best_cost = cost.first[base] + cost.second[base];
    for (int k = 1; k < n; ++k) {
      const int c = cost.first[base + k] + cost.second[base + k];
      if (c < best_cost) best_cost = c, best = k;
    }
    float offset = 0.0f;
    if (best > 0 && best + 1 < n)
      offset = parabola_offset(cost.at(x, y, best - 1), best_cost, cost.at(x, y, best + 1));
    out[x] = static_cast<float>(cost.range.min + best) + offset;
  }
}

// The right pixel xr matches left xr + d; S along that diagonal of the volume.
void select_right_row(const AggregatedCost& cost, int y, float* out) {
  const int n = cost.range.count();
  for (int xr = 0; xr < cost.width; ++xr) {
    const auto diagonal = [&](int k) {
      const int xl = xr + cost.range.min + k;
      return (xl >= 0 && xl < cost.width) ? cost.at(xl, y, k) : -1;
    };
    int best = -1, best_cost = 0;
    for (int k = 0; k < n; ++k) {
      const int c = diagonal(k);
      if (c >= 0 && (best < 0 || c < best_cost)) best_cost = c, best = k;
    }
    if (best < 0) {
      out[xr] = kInvalidDisparity;
      continue;
    }
    float offset = 0.0f;
    if (best > 0 && best + 1 < n && diagonal(best - 1) >= 0 && diagonal(best + 1) >= 0)
      offset = parabola_offset(diagonal(best - 1), best_cost, diagonal(best + 1));
    out[xr] = static_cast<float>(cost.range.min + best) + offset;
  }
}

// Invalidates `self` where the other view does not confirm it; `sign`: kLeftSign or
// kRightSign (stereo_side.h).
long check_against(DisparityMap& self, const DisparityMap& other, float sign, float tolerance) {
  long invalidated = 0;
  for (int y = 0; y < self.height(); ++y) {
    for (int x = 0; x < self.width(); ++x) {
      float& d = self.at(x, y);
      if (std::isnan(d)) continue;
      const long xo = match_column(x, d, sign);
      // Beyond the other image's border nothing can confirm or refute d: aggregation's
      // propagation from the visible neighbours is the best estimate there, so it stays.
      if (xo < 0 || xo >= self.width()) continue;
      const bool confirmed = std::abs(other.at(static_cast<int>(xo), y) - d) <= tolerance;
      if (!confirmed) d = kInvalidDisparity, ++invalidated;
    }
  }
  return invalidated;
}

}  // namespace

PairDisparities select_disparities(const AggregatedCost& cost, int threads) {
  PairDisparities result{DisparityMap(cost.width, cost.height),
                         DisparityMap(cost.width, cost.height)};
  parallel_rows(threads, cost.height, [&](int y) {
    select_left_row(cost, y, result.left.row(y));
    select_right_row(cost, y, result.right.row(y));
  });
  return result;
}

long left_right_check(PairDisparities& disparities, float tolerance) {
  // Both checks must see the unchecked maps: check copies.
  const DisparityMap left = disparities.left, right = disparities.right;
  return check_against(disparities.left, right, kLeftSign, tolerance) +
         check_against(disparities.right, left, kRightSign, tolerance);
}

}  // namespace stereocast::encoder_internal
