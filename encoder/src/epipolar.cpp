// RANSAC on the epipolar geometry and what the inliers say about the pair.
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "sparse_matching.h"

namespace stereocast::encoder_internal {

namespace {

double median_of(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// Distance of the right point to the epipolar line F·left.
double epipolar_distance(const cv::Matx33d& F, const PointPair& p) {
  const cv::Vec3d line = F * cv::Vec3d(p.left_x, p.left_y, 1.0);
  const double n = std::hypot(line[0], line[1]);
  if (n == 0) return 0;
  return std::abs(line[0] * p.right_x + line[1] * p.right_y + line[2]) / n;
}

}  // namespace

EpipolarFit fit_epipolar_geometry(const std::vector<PointPair>& pairs) {
  EpipolarFit fit;
  if (pairs.size() < 8) return fit;
  std::vector<cv::Point2f> left, right;
  for (const PointPair& p : pairs) {
    left.emplace_back(p.left_x, p.left_y);
    right.emplace_back(p.right_x, p.right_y);
  }
  std::vector<std::uint8_t> mask;
  cv::Mat F;
  try {
    F = cv::findFundamentalMat(left, right, cv::FM_RANSAC, 1.0, 0.999, mask);
  } catch (const cv::Exception&) {
    return fit;
  }
  if (F.rows != 3 || F.cols != 3) return fit;
  const cv::Matx33d f(F.ptr<double>());
  double squared = 0;
  std::vector<double> row_offsets;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!mask[i]) continue;
    fit.inliers.push_back(pairs[i]);
    const double distance = epipolar_distance(f, pairs[i]);
    squared += distance * distance;
    row_offsets.push_back(std::abs(pairs[i].left_y - pairs[i].right_y));
  }
  if (!fit.inliers.empty()) fit.residual_px = std::sqrt(squared / double(fit.inliers.size()));
  fit.median_row_offset_px = median_of(row_offsets);
  return fit;
}

bool rows_are_aligned(const EpipolarFit& fit) {
  if (fit.inliers.empty()) return false;
  const std::size_t within = row_aligned(fit.inliers).size();
  return fit.median_row_offset_px <= 1.0 && double(within) >= 0.9 * double(fit.inliers.size());
}

std::vector<PointPair> row_aligned(const std::vector<PointPair>& pairs) {
  std::vector<PointPair> aligned;
  for (const PointPair& p : pairs)
    if (std::abs(p.left_y - p.right_y) <= 2.0f) aligned.push_back(p);
  return aligned;
}

DisparityRange disparity_range_from(const std::vector<PointPair>& support, int width) {
  std::vector<float> d;
  for (const PointPair& p : support) d.push_back(p.left_x - p.right_x);
  std::sort(d.begin(), d.end());
  const auto percentile = [&](double q) {
    return d[static_cast<std::size_t>(std::lround(q * double(d.size() - 1)))];
  };
  const double low = percentile(0.01), high = percentile(0.99);
  // Near surfaces are often seen at grazing angles and carry few features: the far end is
  // widened most.
  const double margin = 0.15 * (high - low) + 8.0;
  DisparityRange range{static_cast<int>(std::floor(low - margin)),
                       static_cast<int>(std::ceil(high * 1.25 + margin + 8.0))};
  range.min = std::max(range.min, -width + 1);
  range.max = std::min(range.max, width - 1);
  return range;
}

}  // namespace stereocast::encoder_internal
