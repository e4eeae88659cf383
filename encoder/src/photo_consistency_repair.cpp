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

// exp(−m / colour_sigma) for each rounded mean |ΔRGB| m, 0..255.
std::vector<float> support_weights(const PhotoConsistencyRepairParameters& p) {
  std::vector<float> weight_of(256);
  for (int s = 0; s < 256; ++s) weight_of[s] = float(std::exp(-s / p.colour_sigma));
  return weight_of;
}

int abs_rgb_sum(const std::uint8_t* a, const std::uint8_t* b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

// Whether pixel (x, y)'s colour disagrees with the other view at its disparity; false where
// the match falls outside the other image (nothing to compare with).
bool mismatching(const StereoSide& side, int x, int y, const AgreementThresholds& t) {
  const float d = side.disparity.at(x, y);
  if (std::isnan(d)) return false;
  const long xo = side.match(x, d);
  return side.inside(xo) && side.colour_difference(x, y, xo) > t.colour_mismatch;
}

// New disparities for the mismatching pixels of one view (NaN: keep the old one).
DisparityMap rematch(const StereoSide& side, DisparityRange range,
                     const PhotoConsistencyRepairParameters& p) {
  const int w = side.self.width(), h = side.self.height();
  DisparityMap result(w, h);
  result.fill(kInvalidDisparity);
  parallel_chunks(p.threads, h, [&](int begin, int end) {
    std::vector<double> cost(range.count());
    SupportCosts costs(side, p);
    for (int y = begin; y < end; ++y) {
      costs.start_row(y);
      for (int x = 0; x < w; ++x) {
        if (!mismatching(side, x, y, p.agreement)) continue;
        costs.centre_on(x);
        int best = -1;
        for (int k = 0; k < range.count(); ++k) {
          cost[k] = costs.cost(range.min + k);
          if (std::isfinite(cost[k]) && (best < 0 || cost[k] < cost[best])) best = k;
        }
        if (best < 0) continue;
        const int current = int(std::lround(side.disparity.at(x, y)));
        const double current_cost = costs.cost(current);
        if (!(cost[best] < p.improvement * current_cost)) continue;
        float offset = 0;
        if (best > 0 && best + 1 < range.count() && std::isfinite(cost[best - 1]) &&
            std::isfinite(cost[best + 1]))
          offset = parabola_offset(cost[best - 1], cost[best], cost[best + 1]);
        result.at(x, y) = float(range.min + best) + offset;
      }
    }
  });
  return result;
}

}  // namespace

double adaptive_support_cost(const StereoSide& side, int x, int y, int d,
                             const PhotoConsistencyRepairParameters& p) {
  const std::vector<float> weight_of = support_weights(p);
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

SupportCosts::SupportCosts(const StereoSide& side, const PhotoConsistencyRepairParameters& p)
    : side_(side),
      radius_(p.radius),
      side_length_(2 * p.radius + 1),
      w_(side.self.width()),
      weight_by_sum_(766),
      truncated_by_sum_(766),
      self_weights_(static_cast<std::size_t>(side_length_) * side_length_),
      other_cache_(static_cast<std::size_t>(w_) * side_length_ * side_length_),
      other_ready_(static_cast<std::size_t>(w_), 0) {
  const std::vector<float> weight_of = support_weights(p);
  for (int s = 0; s <= 765; ++s) {
    // mean_abs_rgb_difference is s / 3.0: the same rounding and the same truncation.
    weight_by_sum_[s] = weight_of[std::lround(s / 3.0)];
    truncated_by_sum_[s] = std::min(s / 3.0, p.truncation);
  }
}

void SupportCosts::start_row(int y) {
  y_ = y;
  q0_ = std::max(0, y - radius_);
  q1_ = std::min(side_.self.height() - 1, y + radius_);
  std::fill(other_ready_.begin(), other_ready_.end(), 0);
  x_ = -1;
}

void SupportCosts::window_weights(const Image& image, int column, float* weights) const {
  const std::uint8_t* centre = &image.at(column, y_);
  for (int qy = q0_; qy <= q1_; ++qy)
    for (int dx = -radius_; dx <= radius_; ++dx) {
      const int q = column + dx;
      if (q < 0 || q >= w_) continue;
      weights[(qy - q0_) * side_length_ + dx + radius_] =
          weight_by_sum_[abs_rgb_sum(&image.at(q, qy), centre)];
    }
}

void SupportCosts::centre_on(int x) {
  x_ = x;
  window_weights(side_.self, x, self_weights_.data());
}

const float* SupportCosts::other_weights(int column) {
  float* weights =
      other_cache_.data() + static_cast<std::size_t>(column) * side_length_ * side_length_;
  if (other_ready_[column]) return weights;
  window_weights(side_.other, column, weights);
  other_ready_[column] = 1;
  return weights;
}

double SupportCosts::cost(int d) {
  const int x = x_, xo = x + int(side_.sign) * d;
  if (xo < 0 || xo >= w_) return INFINITY;
  const float* other = other_weights(xo);
  // The definition's order: rows, then columns, each term in double.
  const int lo = std::max(-radius_, std::max(-x, -xo));
  const int hi = std::min(radius_, std::min(w_ - 1 - x, w_ - 1 - xo));
  double sum = 0, total = 0;
  for (int qy = q0_; qy <= q1_; ++qy) {
    const std::uint8_t* self_row = side_.self.row(qy);
    const std::uint8_t* other_row = side_.other.row(qy);
    const int row = (qy - q0_) * side_length_ + radius_;
    for (int dx = lo; dx <= hi; ++dx) {
      const double weight = self_weights_[row + dx] * other[row + dx];
      sum += weight *
             truncated_by_sum_[abs_rgb_sum(self_row + 3 * (x + dx), other_row + 3 * (xo + dx))];
      total += weight;
    }
  }
  return total > 0 ? sum / total : INFINITY;
}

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
