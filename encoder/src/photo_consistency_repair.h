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

// Re-matches the mismatching pixels of both views over `range`; a new disparity is kept
// only where the other view's (possibly new) disparity confirms it. Returns how many pixels
// of the two views changed.
long repair_photo_inconsistent(PairDisparities& pair, const Image& left, const Image& right,
                               DisparityRange range,
                               const PhotoConsistencyRepairParameters& parameters);

}  // namespace stereocast::encoder_internal
