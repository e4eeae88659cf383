// Re-matching the pixels whose colour disagrees with the other view at their disparity.
//
// Census over a 9x7 window and SGM's smoothness both favour the surface that fills most of a
// window, so a structure a few pixels thin in front of a distant one (a lamp's arm, a
// cable) takes the background's disparity in both views. Its pixels are then visibly wrong
// where the other view shows the background at that disparity. Those pixels alone are
// matched again with adaptive support weights (Yoon & Kweon 2006): every window pixel counts
// by its colour likeness to the centre in both views, so the thin structure's own pixels
// carry the cost, not the background around them.
#pragma once

#include <vector>

#include "stereo_side.h"

namespace stereocast::encoder_internal {

struct PhotoConsistencyRepairParameters {
  int radius = 4;            // support window (2·radius + 1)²
  double colour_sigma = 10;  // support weight exp(−(mean |ΔRGB|) / colour_sigma) in each view
  double truncation = 40;    // per-pixel mean |ΔRGB| is truncated here
  // A new disparity is taken only when its cost is below this share of the current one's.
  double improvement = 0.5;
  // A pixel is re-matched when its colour differs from its match's by more than
  // agreement.colour_mismatch; the views' new disparities must confirm each other within
  // agreement.consistency_px.
  AgreementThresholds agreement;
  int threads = 1;
};

// The adaptive-support cost of integer disparity d at (x, y) of `side`: over the window of
// `radius`, Σ w·min(mean |ΔRGB| of the pixel and its match, truncation) / Σ w, each pixel's
// weight w the product of its support weights to the centre in each view; infinite where the
// centre's match is outside the other image. The definition, one window at a time.
double adaptive_support_cost(const StereoSide& side, int x, int y, int d,
                             const PhotoConsistencyRepairParameters& parameters);

// The same costs for the pixels of one row, as the repair computes them: the support weights
// of each window in `self` once per pixel, those of `other` once per column, and the colour
// differences' weights and truncations looked up by the integer sum of |ΔRGB|, in the same
// order of arithmetic (equal to the definition, bit for bit; test_encoder checks it).
class SupportCosts {
 public:
  SupportCosts(const StereoSide& side, const PhotoConsistencyRepairParameters& parameters);
  // The row the next calls are about (forgets the other view's columns of the last one).
  void start_row(int y);
  // Centres the self weights on column x of the row (before cost() for that column).
  void centre_on(int x);
  double cost(int d);  // of the centred column

 private:
  // The support weights of the window around (column, row) of `image` to its centre, by
  // window position (those outside the image left as they are).
  void window_weights(const Image& image, int column, float* weights) const;
  const float* other_weights(int column);
  const StereoSide& side_;
  const int radius_, side_length_, w_;
  int y_ = 0, q0_ = 0, q1_ = 0;
  std::vector<float> weight_by_sum_;      // weight_of[round(s / 3)] for |ΔRGB| sums s, 0..765
  std::vector<double> truncated_by_sum_;  // min(s / 3, truncation)
  int x_ = -1;
  std::vector<float> self_weights_;
  std::vector<float> other_cache_;
  std::vector<char> other_ready_;
};

// Re-matches the mismatching pixels of both views over `range`; a new disparity is kept
// only where the other view's (possibly new) disparity confirms it. Returns how many pixels
// of the two views changed.
long repair_photo_inconsistent(PairDisparities& pair, const Image& left, const Image& right,
                               DisparityRange range,
                               const PhotoConsistencyRepairParameters& parameters);

}  // namespace stereocast::encoder_internal
