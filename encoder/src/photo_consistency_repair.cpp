#include "photo_consistency_repair.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "disparity_selection.h"
#include "parallel_rows.h"
#include "stereo_side.h"

namespace stereocast::encoder_internal {
namespace {

// Whether pixel (x, y)'s colour disagrees with the other view at its disparity; false where
// the match falls outside the other image (nothing to compare with).
bool mismatching(const StereoSide& side, int x, int y, const AgreementThresholds& t) {
  const float d = side.disparity.at(x, y);
  if (std::isnan(d)) return false;
  const long xo = side.match(x, d);
  return side.inside(xo) && side.colour_difference(x, y, xo) > t.colour_mismatch;
}

// The adaptive-support cost of integer disparity d at (x, y); infinite where the centre's
// match is outside the other image.
double support_cost(const StereoSide& side, int x, int y, int d,
                    const std::vector<float>& weight_of,
                    const PhotoConsistencyRepairParameters& p) {
  const int w = side.self.width(), h = side.self.height();
  const int xo = x + int(side.sign) * d;
  if (xo < 0 || xo >= w) return INFINITY;
  const std::uint8_t* centre = &side.self.at(x, y);
  const std::uint8_t* centre_other = &side.other.at(xo, y);
  double sum = 0, total = 0;
  for (int qy = std::max(0, y - p.radius); qy <= std::min(h - 1, y + p.radius); ++qy) {
    for (int dx = -p.radius; dx <= p.radius; ++dx) {
      const int qx = x + dx, qo = xo + dx;
      if (qx < 0 || qx >= w || qo < 0 || qo >= w) continue;
      const std::uint8_t* q = &side.self.at(qx, qy);
      const std::uint8_t* r = &side.other.at(qo, qy);
      const double weight = weight_of[std::lround(mean_abs_rgb_difference(q, centre))] *
                            weight_of[std::lround(mean_abs_rgb_difference(r, centre_other))];
      sum += weight * std::min(mean_abs_rgb_difference(q, r), p.truncation);
      total += weight;
    }
  }
  return total > 0 ? sum / total : INFINITY;
}

// New disparities for the mismatching pixels of one view (NaN: keep the old one).
DisparityMap rematch(const StereoSide& side, DisparityRange range,
                     const PhotoConsistencyRepairParameters& p) {
  const int w = side.self.width(), h = side.self.height();
  std::vector<float> weight_of(256);
  for (int s = 0; s < 256; ++s) weight_of[s] = float(std::exp(-s / p.colour_sigma));
  DisparityMap result(w, h);
  result.fill(kInvalidDisparity);
  parallel_rows(p.threads, h, [&](int y) {
    std::vector<double> cost(range.count());
    for (int x = 0; x < w; ++x) {
      if (!mismatching(side, x, y, p.agreement)) continue;
      int best = -1;
      for (int k = 0; k < range.count(); ++k) {
        cost[k] = support_cost(side, x, y, range.min + k, weight_of, p);
        if (std::isfinite(cost[k]) && (best < 0 || cost[k] < cost[best])) best = k;
      }
      if (best < 0) continue;
      const int current = int(std::lround(side.disparity.at(x, y)));
      const double current_cost = support_cost(side, x, y, current, weight_of, p);
      if (!(cost[best] < p.improvement * current_cost)) continue;
      float offset = 0;
      if (best > 0 && best + 1 < range.count() && std::isfinite(cost[best - 1]) &&
          std::isfinite(cost[best + 1]))
        offset = parabola_offset(cost[best - 1], cost[best], cost[best + 1]);
      result.at(x, y) = float(range.min + best) + offset;
    }
  });
  return result;
}

}  // namespace

long repair_photo_inconsistent(PairDisparities& pair, const Image& left, const Image& right,
                               DisparityRange range,
                               const PhotoConsistencyRepairParameters& parameters) {
  const DisparityMap new_left = rematch(left_side(pair, left, right), range, parameters);
  const DisparityMap new_right = rematch(right_side(pair, left, right), range, parameters);
  const float tolerance = parameters.agreement.consistency_px;
  const int w = left.width(), h = left.height();
  // The disparity each view would have after the repair, for the other's confirmation.
  const auto after = [](const DisparityMap& fresh, const DisparityMap& old, int x, int y) {
    return std::isnan(fresh.at(x, y)) ? old.at(x, y) : fresh.at(x, y);
  };
  long changed = 0;
  DisparityMap left_out = pair.left, right_out = pair.right;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (const float d = new_left.at(x, y); !std::isnan(d)) {
        const long xr = match_column(x, d, kLeftSign);
        if (xr >= 0 && xr < w &&
            std::abs(after(new_right, pair.right, int(xr), y) - d) <= tolerance)
          left_out.at(x, y) = d, ++changed;
      }
      if (const float d = new_right.at(x, y); !std::isnan(d)) {
        const long xl = match_column(x, d, kRightSign);
        if (xl >= 0 && xl < w && std::abs(after(new_left, pair.left, int(xl), y) - d) <= tolerance)
          right_out.at(x, y) = d, ++changed;
      }
    }
  }
  pair.left = std::move(left_out);
  pair.right = std::move(right_out);
  return changed;
}

}  // namespace stereocast::encoder_internal
