// Rectification of a pair that is not rectified: both images are resampled into views that
// form a rectified pair (one P, centres apart along U), the dense stage runs there, and the
// δ found there is expressed again for each original view.
#pragma once

#include <vector>

#include "disparity_types.h"
#include "sparse_matching.h"
#include "stereocast/camera.h"

namespace stereocast::encoder_internal {

struct PairRectification {
  // Original pixel (x, y, 1) -> homogeneous rectified pixel, for each view.
  Mat3 to_rectified_first, to_rectified_second;
  // The rectified views. Calibrated: the rig's centres with one shared P, so the rectified δ
  // describes scene points. Uncalibrated: the original (default) views, because nothing
  // relates the homographies to a metric model; δ is then the default pair's δ of the
  // rectified disparity.
  View first, second;
  double baseline = 0;
  bool calibrated = true;
  // The rectified images' size: the union of both images' rectified fields (rectifying
  // shifts each image sideways, and the part of one that the other needs must not be cut),
  // at most twice the original size each way.
  int width = 0, height = 0;
};

// Fusiello-style rectification of a calibrated pair whose `second` camera lies to the
// right of `first`: both rotated to x along C_second − C_first, z as close as possible to
// the mean optical axis, one K (the mean focal length). kInvalidArgument when the centres coincide,
// the sizes differ, or the baseline runs within 45° of an optical axis (the rectified images would
// not cover the originals).
Result<PairRectification> rectify_calibrated(const View& first, const View& second);

// Homographies from the RANSAC inliers (left -> right) and their fundamental matrix
// (cv::stereoRectifyUncalibrated). kInvalidArgument if OpenCV finds none.
Result<PairRectification> rectify_uncalibrated(const std::vector<PointPair>& inliers,
                                               const View& first, const View& second);

// Whether the second view of a calibrated pair lies to the right of the first (along the
// mean of their image x-axes).
bool second_is_right_of(const View& first, const View& second);

// The inliers in rectified coordinates (same order).
std::vector<PointPair> to_rectified(const std::vector<PointPair>& pairs,
                                    const PairRectification& rectification);

// `image` resampled into its rectified view, width x height (bilinear, edge pixels repeated
// outside).
Image resample_rectified(const Image& image, const Mat3& to_rectified, int width, int height);

// δ for every pixel of `original` from the rectified δ map: the rectified sample nearest the
// pixel's rectified position (nearest, not interpolated, so that depth edges stay sharp);
// calibrated, the scene point it describes is projected into `original`. Pixels outside the
// rectified field are filled from the background side.
DeltaMap delta_for_original(const View& original, const Mat3& to_rectified, const View& rectified,
                            const DeltaMap& rectified_delta, bool calibrated);

}  // namespace stereocast::encoder_internal
