// Sparse correspondences between two images: feature detection and description, FLANN
// nearest neighbours, Lowe's ratio test and a symmetric check (features.cpp), then RANSAC on
// the epipolar geometry (epipolar.cpp).
#pragma once

#include <vector>

#include "disparity_types.h"
#include "stereocast/encoder.h"

namespace stereocast::encoder_internal {

// A correspondence in full-resolution pixel coordinates.
struct PointPair {
  float left_x = 0, left_y = 0, right_x = 0, right_y = 0;
};

struct FeatureMatches {
  int keypoints_left = 0, keypoints_right = 0;
  std::vector<PointPair> pairs;  // passed the ratio test both ways and are mutual
};

// Detects on images scaled so that their longer side is at most `max_side` (coordinates are
// returned at full resolution). Keypoints are put in a canonical order before description
// and FLANN's random state is fixed, so the result does not depend on the thread count.
// kInvalidArgument if OpenCV fails.
Result<FeatureMatches> match_features(const Image& left, const Image& right, FeatureKind kind,
                                      int max_side, int threads);

struct EpipolarFit {
  std::vector<PointPair> inliers;
  double residual_px = 0;           // RMS distance of inliers to their epipolar lines
  double median_row_offset_px = 0;  // median |left_y − right_y| of the inliers
};

// RANSAC fundamental matrix (1 px threshold, 0.999 confidence). Fewer than 8 pairs, or a
// failed fit, leaves the inlier list empty.
EpipolarFit fit_epipolar_geometry(const std::vector<PointPair>& pairs);

// Whether the inliers agree with a rectified pair: rows aligned (median |Δy| <= 1 px and
// 90% within 2 px).
bool rows_are_aligned(const EpipolarFit& fit);

// The inliers of a rectified pair: |Δy| <= 2 px.
std::vector<PointPair> row_aligned(const std::vector<PointPair>& pairs);

// The candidate disparities (left_x − right_x) for dense matching: the 1st to 99th
// percentile of the support points, widened by a margin of 15% of that span plus 8 px, and
// the far end also by a quarter (the support points rarely reach the nearest surfaces), within
// ±width.
DisparityRange disparity_range_from(const std::vector<PointPair>& support, int width);

}  // namespace stereocast::encoder_internal
