// Dense disparities for both views of a rectified pair (left camera first).
#pragma once

#include "disparity_types.h"
#include "photo_consistency_repair.h"
#include "segment_plane_repair.h"
#include "sgm.h"
#include "stereo_side.h"

namespace stereocast::encoder_internal {

struct DenseParameters {
  SgmParameters sgm;
  // When the views agree about a pixel: one set of thresholds for every stage.
  AgreementThresholds agreement;
  // Pixels x candidates above which the pair is matched at half resolution first.
  double max_volume = 48e6;
  int refinement_band = 2;    // ±px searched around the upsampled coarse disparity
  int refinement_window = 2;  // box radius of the refinement cost
  // Final joint bilateral mean of every disparity over the colour image, among the window's
  // disparities within `smoothing_within` px of the centre's (sub-pixel noise on surfaces,
  // never across a depth step); radius 0 = off.
  int smoothing_radius = 3;
  double smoothing_colour_sigma = 12;
  double smoothing_spatial_sigma = 2;
  float smoothing_within = 2.0f;
  // Last, the pixels whose colour disagrees with the other view at their disparity (thin
  // structures given the background's) are matched again (photo_consistency_repair.h), at
  // the level matched over the whole range.
  bool repair_mismatching = true;
  PhotoConsistencyRepairParameters repair;
  // Then, per colour segment, the unreliable pixels or those off the segment's plane take
  // the plane that explains them best (segment_plane_repair.h), at the same level.
  bool repair_segments = true;
  SegmentPlaneRepairParameters segments;
  int threads = 1;
};

// What the stages found, for reports and tests.
struct DenseStatistics {
  int levels = 1;                    // 1 = matched at full resolution
  double inconsistent_fraction = 0;  // of both views' pixels at full resolution
};

// Disparities for every pixel of both views (no NaN): SGM over `range` (at the finest
// level whose volume fits), left-right check, inconsistent pixels filled from the
// background side and then set by an edge-aware weighted median of their trusted
// neighbours, then every disparity smoothed by a joint bilateral mean on the colour image
// (DenseParameters::smoothing_*), the pixels that still disagree in colour with the other
// view matched again with adaptive support weights, and, per colour segment, the unreliable
// pixels or those off its plane given the plane that explains them best. Preconditions:
// equal sizes, range.min <= range.max.
PairDisparities dense_disparities(const Image& left, const Image& right, DisparityRange range,
                                  const DenseParameters& parameters,
                                  DenseStatistics* statistics = nullptr);

// Half-size image: the mean of each 2x2 block (the last row/column repeated for odd sizes).
Image half_size(const Image& image);

}  // namespace stereocast::encoder_internal
