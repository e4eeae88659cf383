// The encoder: a hyper-stereo pair (or a single view with known generalized disparity) in,
// reference views with dense δ maps out (AccessUnit views, see access_unit.h).
//
// Pipeline for a pair whose δ is not given:
//   1. sparse correspondences: features (SIFT, ORB or AKAZE), FLANN matching with Lowe's
//      ratio test and a symmetric check, RANSAC on the epipolar geometry;
//   2. rectification: cameras that form a rectified pair (equal P up to scale, centres apart
//      along U) are used as they are, if the matches agree (rows aligned); cameras that do
//      not are rotated to a common orientation (Fusiello) and both images resampled; images
//      whose matches do not line up (no rig, or a rig that does not fit them) are rectified
//      with homographies from the matches (cv::stereoRectifyUncalibrated). Resampled pairs
//      are matched in the rectified images and their δ brought back to the original pixels
//      (the diagnostics' notes say what was done);
//   3. densification (encoder/src/dense_disparity.cpp, where the stages are called in
//      order): census matching cost over the disparity range the support points span,
//      semi-global aggregation (8 paths) and sub-pixel selection, or for large inputs the
//      same at half size first and a band search at full resolution; the left-right check,
//      its inconsistent pixels filled from the background side and by an edge-aware weighted
//      median; a joint bilateral mean; the pixels whose colour disagrees with their match
//      matched again with adaptive support weights; per colour segment, its unreliable
//      pixels or those off its plane given the plane that explains them best;
//   4. δ for each view with its camera: δ = D·|U| / b (spec/conventions.md).
// δ given for a view (from a δ, depth or disparity file) is used as it is, never
// re-estimated; its unknown samples are filled from the background side.
//
// Every result is a function of the inputs and options only: the thread count changes the
// time taken, never a single output value.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stereocast/access_unit.h"
#include "stereocast/camera.h"
#include "stereocast/image.h"
#include "stereocast/rig_file.h"
#include "stereocast/status.h"

namespace stereocast {

enum class FeatureKind { kSift, kOrb, kAkaze };

// Speed against accuracy of the dense stage (stereocast-enc --preset):
//   kBest:     every stage (the default);
//   kBalanced: the colour-segment plane repair skipped, the rest as kBest;
//   kLive:     without the two repair stages, with a lighter final smoothing, and ORB
//              features (unless `features` says otherwise).
// Measured per preset (time per 1080p frame, Middlebury bad-1): docs/encoder_presets.md.
enum class EncoderPreset { kBest, kBalanced, kLive };

// "sift", "orb", "akaze" and "best", "balanced", "live" (the tools' and bindings' names);
// anything else: nothing.
std::optional<FeatureKind> parse_feature_kind(std::string_view name);
std::optional<EncoderPreset> parse_encoder_preset(std::string_view name);

struct EncoderOptions {
  EncoderPreset preset = EncoderPreset::kBest;
  // The sparse stage's features; none: the preset's, ORB for kLive (the same bad-1 on
  // Middlebury as SIFT within 0.01 points, in half the time of both pairs, a ninth of the
  // features' time), SIFT otherwise.
  std::optional<FeatureKind> features;
  // Worker threads for every stage (OpenCV's included); 0 = all hardware threads.
  int threads = 0;
  // Fewer RANSAC inliers than this fails with EncodeFailure::kTooFewMatches.
  int min_inliers = 24;
  // Largest cost volume (pixels x disparities) matched at full resolution; larger inputs
  // are matched at half (quarter, ...) resolution and refined at full resolution.
  double max_full_resolution_volume = 48e6;
};

// One view to encode. `known_delta`, when present, has the image's size and holds δ relative
// to `camera.view` (NaN = unknown): it is used instead of an estimate.
struct ViewInput {
  RigCamera camera;
  Image texture;
  std::optional<DeltaMap> known_delta;
};

// What the sparse stage found (all zero when it did not run).
struct MatchReport {
  int keypoints_left = 0, keypoints_right = 0;
  int matches = 0;                             // after the ratio test and the symmetric check
  int inliers = 0;                             // consistent with the RANSAC epipolar geometry
  double residual_px = 0;                      // RMS distance of inliers to their epipolar lines
  double median_row_offset_px = 0;             // median |y_left - y_right| of the inliers
  float disparity_min = 0, disparity_max = 0;  // search range the support points gave
  // Inlier pairs, left (x, y) -> right (x, y), in left-image pixels.
  std::vector<SparseCorrespondence> inlier_pairs;
};

// Wall time of each stage in seconds.
struct StageTimes {
  double features = 0;       // detection and description, both images
  double matching = 0;       // FLANN, ratio and symmetric checks, RANSAC
  double densification = 0;  // cost, aggregation, consistency, filling, refinement
  double conversion = 0;     // disparity -> δ, given maps -> δ, background filling
};

// Filled as far as the encode got, also when it fails.
struct EncodeDiagnostics {
  MatchReport matches;
  StageTimes times;
  // Facts the caller should show (e.g. "no rig: the pair is taken as rectified ...").
  std::vector<std::string> notes;
};

// The default cameras for a pair without a rig: both f = width, principal point at the image
// centre, R = I, "left" at the origin and "right" at (1, 0, 0).
RigCamera default_left_camera(int width, int height);
RigCamera default_right_camera(int width, int height);

// Encodes one frame. `right` may be absent only when `left.known_delta` is given (the
// paper's minimal broadcast: one reference image and its disparity image). The result has
// one ReferenceView per input view, in order, each with δ for every pixel (no NaN) and,
// for a pair, the sparse inlier correspondences. Errors, by the kind of failure a caller
// reacts to: kSizeMismatch (images, maps or rig sizes disagree), kInvalidArgument (a lone view
// without δ, a pair under 16 px a side to match, bad options), kLimitExceeded (a view beyond
// limits.h, so its stream could not be decoded), kTooFewMatches (a textureless pair, or two
// different scenes), kUnsupportedInput (a valid rig this version cannot encode: a baseline
// near an optical axis, a pair no homographies rectify).
Result<std::vector<ReferenceView>> encode_frame(const ViewInput& left,
                                                const std::optional<ViewInput>& right,
                                                const EncoderOptions& options,
                                                EncodeDiagnostics* diagnostics = nullptr);

// Known δ from the maps users already have, for `view` (the result has the view's size;
// NaN where the map says "unknown"). Sizes must match the view (kSizeMismatch).
//   disparity_px: classic disparity of a rectified pair `baseline` apart; values equal to
//                 `unknown_value` are unknown, others are divided by `scale`;
//   depth:        along the optical axis; non-finite or <= 0 is unknown.
Result<DeltaMap> delta_from_disparity_map(const View& view, const Plane<float>& disparity_raw,
                                          double baseline, double scale, float unknown_value);
Result<DeltaMap> delta_from_depth_map(const View& view, const Plane<float>& depth);

// Fills every unknown (NaN) sample of `delta` from the background side: along each row, a
// run of unknowns takes the smaller δ (the farther) of the known samples that bound it;
// rows with no known sample take the column-wise result. A map with no known sample at all
// stays unknown (returns false).
bool fill_unknown_from_background(DeltaMap& delta);

}  // namespace stereocast
