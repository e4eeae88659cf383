// Edge-aware smoothing of filled disparities: a weighted median whose weights follow the
// colour image, so a hole next to an edge takes the disparity of the side that looks like it.
#pragma once

#include "disparity_types.h"

namespace stereocast::encoder_internal {

struct WeightedMedianParameters {
  int radius = 7;            // window (2r + 1)²
  double colour_sigma = 12;  // per-channel mean absolute difference, grey levels
  double spatial_sigma = 5;  // pixels
};

// Replaces each disparity where `targets` is 1 by the weighted median of the disparities in
// its window at pixels where `targets` is 0 (trusted), weighted by colour similarity to the
// centre in `guide` (RGB) and by distance. A target without trusted neighbours keeps its
// value. `disparity` has no NaN. The output depends only on the inputs (reads from a copy).
void weighted_median_at(DisparityMap& disparity, const Mask& targets, const Image& guide,
                        const WeightedMedianParameters& parameters, int threads);
// The definition: samples gathered in a vector of pairs and sorted with std::sort.
// weighted_median_at keeps them sorted as it gathers them (insertion into a fixed array,
// cheaper for the ≤ 225 samples of a window than std::sort once gathered, 328 against 384 ms
// at 1080p, radius 3, a fifth of the pixels targets), each sample one 64-bit key that orders
// as the pair does (one comparison instead of two), and reads rows by pointer; the tests
// compare the two (equal: both order the samples by (value, weight) and sum the weights in
// the same order).
void weighted_median_at_reference(DisparityMap& disparity, const Mask& targets, const Image& guide,
                                  const WeightedMedianParameters& parameters, int threads);

// Joint bilateral mean at each target over the window's disparities within `within` px of
// the centre's (so it smooths sub-pixel noise on a surface, never across a depth step).
// It runs the window one offset at a time along whole rows (dense_rows.h, a loop per CPU
// level), for every pixel, and keeps the targets' results: for the dense stage's all-pixel
// masks.
void bilateral_mean_refine(DisparityMap& disparity, const Mask& targets, const Image& guide,
                           const WeightedMedianParameters& parameters, float within, int threads);
// The definition, one pixel's window at a time; the tests compare the two (equal: each
// pixel's terms are added in the same order, in double).
void bilateral_mean_refine_reference(DisparityMap& disparity, const Mask& targets,
                                     const Image& guide, const WeightedMedianParameters& parameters,
                                     float within, int threads);

}  // namespace stereocast::encoder_internal
