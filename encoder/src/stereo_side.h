// The two views of a rectified pair as a dense stage sees them, and the tests of agreement
// between them that every stage uses, each defined and named once.
//
// One convention (disparity_types.h): a pixel at column x of the left view matches column
// x − d of the right view, a pixel of the right view column x + d of the left one.
#pragma once

#include <cmath>

#include "disparity_types.h"

namespace stereocast::encoder_internal {

// −1 for the left view (its match is at x − d), +1 for the right view (at x + d).
inline constexpr float kLeftSign = -1.0f, kRightSign = +1.0f;

// The column of the other view nearest the match of column x at disparity d.
inline long match_column(int x, float d, float sign) { return std::lround(float(x) + sign * d); }

// The thresholds of agreement between the views, shared by the stages (DenseParameters).
struct AgreementThresholds {
  // The views confirm each other at a pixel when the other view's disparity at its match is
  // within this many px of its own: the left-right check, the confirmation of re-matched
  // disparities, a reliable pixel, and (nearer by more) an occluding other view.
  float consistency_px = 1.0f;
  // A pixel's colour agrees with its match's when their mean absolute RGB difference is at
  // most this many grey levels (a reliable pixel needs it too).
  double colour_agreement = 20;
  // The photometric repair re-matches the pixels whose colour differs from their match's by
  // more than this.
  double colour_mismatch = 24;
};

// The view a stage works on (`self`), the other one, and their disparities.
struct StereoSide {
  const Image& self;
  const Image& other;
  DisparityMap& disparity;
  const DisparityMap& other_disparity;
  float sign;  // kLeftSign or kRightSign

  long match(int x, float d) const { return match_column(x, d, sign); }
  bool inside(long column) const { return column >= 0 && column < other.width(); }
  // Mean |ΔRGB| between pixel (x, y) and the other view's column `column` of the row.
  double colour_difference(int x, int y, long column) const {
    return mean_abs_rgb_difference(&self.at(x, y), &other.at(int(column), y));
  }
  // The other view confirms disparity d in row y at its match `column` (inside).
  bool confirmed(int y, float d, long column, const AgreementThresholds& t) const {
    return std::abs(other_disparity.at(int(column), y) - d) <= t.consistency_px;
  }
  // Left-right consistent and of its match's colour; false where the match is outside.
  bool reliable(int x, int y, const AgreementThresholds& t) const {
    const float d = disparity.at(x, y);
    const long column = match(x, d);
    return inside(column) && confirmed(y, d, column, t) &&
           colour_difference(x, y, column) <= t.colour_agreement;
  }
};

inline StereoSide left_side(PairDisparities& pair, const Image& left, const Image& right) {
  return {left, right, pair.left, pair.right, kLeftSign};
}
inline StereoSide right_side(PairDisparities& pair, const Image& left, const Image& right) {
  return {right, left, pair.right, pair.left, kRightSign};
}

}  // namespace stereocast::encoder_internal
