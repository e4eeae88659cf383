// The encoder's pipeline (encoder.h): checks, sparse stage, dense stage, δ.
#include "stereocast/encoder.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <new>
#include <string>
#include <utility>

#include "delta_conversion.h"
#include "dense_disparity.h"
#include "parallel_rows.h"
#include "rectification.h"
#include "sparse_matching.h"
#include "stereocast/limits.h"
#include "undistortion.h"

namespace stereocast {

using namespace encoder_internal;

namespace {

constexpr int kFeatureMaxSide = 1024;

class StageClock {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return seconds;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

RigCamera default_camera(const char* name, int width, int height, double x) {
  const double f = width;
  Mat3 K = Mat3::identity();
  K(0, 0) = K(1, 1) = f;
  K(0, 2) = (width - 1) / 2.0;
  K(1, 2) = (height - 1) / 2.0;
  Result<View> view = View::from_krc(K, Mat3::identity(), {x, 0, 0}, width, height);
  assert(view.ok());
  return RigCamera{name, std::move(view).value(), K, Mat3::identity()};
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// The encoder never writes a stream its decoder would refuse: every view within the sides of
// limits.h, and a unit's views within its decoded-size budget (spec/bitstream.md §11).
Status check_unit_budget(const Image& texture, int views) {
  const std::uint64_t samples = std::uint64_t(texture.width()) * std::uint64_t(texture.height());
  if (samples * std::uint64_t(views) > limits::kMaxUnitSamples)
    return Status(ErrorCode::kLimitExceeded,
                  std::to_string(views) + " views of " +
                      size_text(texture.width(), texture.height()) + " exceed a unit's " +
                      std::to_string(limits::kMaxUnitSamples) + " decoded samples");
  return Status::Ok();
}

// Matching needs images with room for features and a support window around them: a pair
// smaller than this has no disparity to estimate (give its δ instead).
constexpr int kMinMatchSide = 16;

Status check_matchable(const Image& texture) {
  if (texture.width() < kMinMatchSide || texture.height() < kMinMatchSide)
    return Status(ErrorCode::kInvalidArgument,
                  "the images are " + size_text(texture.width(), texture.height()) +
                      ": matching needs at least " + std::to_string(kMinMatchSide) + "x" +
                      std::to_string(kMinMatchSide) +
                      " pixels (give a smaller pair its δ, depth or disparity)");
  return Status::Ok();
}

Status check_view(const ViewInput& input, const char* which) {
  const View& v = input.camera.view;
  if (input.texture.empty() || input.texture.channels() != 3)
    return Status(ErrorCode::kInvalidArgument, std::string(which) + " image is empty or not RGB");
  if (!limits::side_ok(input.texture.width(), input.texture.height()))
    return Status(ErrorCode::kLimitExceeded,
                  std::string(which) + " image is " +
                      size_text(input.texture.width(), input.texture.height()) +
                      "; a view's sides must be 1.." + std::to_string(limits::kMaxSide));
  if (input.texture.width() != v.width() || input.texture.height() != v.height())
    return Status(ErrorCode::kSizeMismatch,
                  std::string(which) + " image is " +
                      size_text(input.texture.width(), input.texture.height()) +
                      " but its camera '" + input.camera.name + "' is " +
                      size_text(v.width(), v.height()));
  if (input.known_delta && !input.known_delta->same_size(input.texture))
    return Status(ErrorCode::kSizeMismatch,
                  std::string(which) + " δ map is " +
                      size_text(input.known_delta->width(), input.known_delta->height()) +
                      " but its image is " + size_text(v.width(), v.height()));
  return Status::Ok();
}

// A rectified pair: equal P up to a positive scale, centres apart along U.
struct RectifiedPair {
  double baseline = 0;
  bool second_is_right = true;  // the second camera lies in the +U direction of the first
};

Result<RectifiedPair> rectified_pair(const View& first, const View& second) {
  const double scale = norm(second.U()) / norm(first.U());
  double largest = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) largest = std::max(largest, std::abs(first.P()(r, c)));
  const Vec3 offset = second.C() - first.C();
  const double baseline = norm(offset);
  const bool same_p = max_abs_difference(second.P(), first.P() * scale) <= 1e-6 * scale * largest;
  const bool along_u =
      baseline > 0 && norm(cross(offset, first.U())) <= 1e-6 * baseline * norm(first.U());
  if (!same_p || !along_u || first.width() != second.width() || first.height() != second.height())
    return Status(ErrorCode::kInvalidArgument,
                  "the rig's cameras are not a rectified pair (equal K and R, centres apart "
                  "along the image x-axis)");
  return RectifiedPair{baseline, dot(offset, first.U()) > 0};
}

ReferenceView reference_of(const ViewInput& input, DeltaMap delta) {
  return ReferenceView{input.camera.name, input.camera.view, input.texture, std::move(delta), {},
                       std::nullopt};
}

}  // namespace

std::optional<FeatureKind> parse_feature_kind(std::string_view name) {
  if (name == "sift") return FeatureKind::kSift;
  if (name == "orb") return FeatureKind::kOrb;
  if (name == "akaze") return FeatureKind::kAkaze;
  return std::nullopt;
}

std::optional<EncoderPreset> parse_encoder_preset(std::string_view name) {
  if (name == "best") return EncoderPreset::kBest;
  if (name == "balanced") return EncoderPreset::kBalanced;
  if (name == "live") return EncoderPreset::kLive;
  return std::nullopt;
}

namespace {

// `status` with its code replaced: a failure kind the caller's exit code depends on.
Status as(ErrorCode code, const Status& status) { return Status(code, status.message()); }

// The sparse stage: features, matches, RANSAC inliers (reported in `diagnostics`). The
// preset's ORB features (kLive), where they give fewer inliers than the encoder needs
// (smooth textures starve a corner detector), give way to SIFT's: the faster features never
// fail a pair that the default ones match.
Result<EpipolarFit> sparse_matches(const Image& left, const Image& right,
                                   const EncoderOptions& options, int threads,
                                   EncodeDiagnostics& diagnostics) {
  StageClock clock;
  const bool orb_first = !options.features && options.preset == EncoderPreset::kLive;
  FeatureKind kind = options.features.value_or(orb_first ? FeatureKind::kOrb : FeatureKind::kSift);
  diagnostics.times.features = 0;
  diagnostics.times.matching = 0;
  while (true) {
    Result<FeatureMatches> matches = match_features(left, right, kind, kFeatureMaxSide, threads);
    diagnostics.times.features += clock.lap();
    if (!matches.ok()) return matches.status();
    EpipolarFit fit = fit_epipolar_geometry(matches->pairs);
    diagnostics.times.matching += clock.lap();
    if (kind == FeatureKind::kOrb && orb_first &&
        static_cast<int>(fit.inliers.size()) < options.min_inliers) {
      kind = FeatureKind::kSift;
      continue;
    }
    MatchReport& report = diagnostics.matches;
    report.keypoints_left = matches->keypoints_left;
    report.keypoints_right = matches->keypoints_right;
    report.matches = static_cast<int>(matches->pairs.size());
    report.inliers = static_cast<int>(fit.inliers.size());
    report.residual_px = fit.residual_px;
    report.median_row_offset_px = fit.median_row_offset_px;
    return fit;
  }
}

// The support points (`support`, rectified coordinates) that are row-aligned, and the
// disparity range they give; `original` holds the same pairs in the input images' pixels,
// which the report keeps.
Result<DisparityRange> support_range(const std::vector<PointPair>& original,
                                     const std::vector<PointPair>& support, int width,
                                     const EncoderOptions& options,
                                     EncodeDiagnostics& diagnostics) {
  MatchReport& report = diagnostics.matches;
  std::vector<PointPair> aligned;
  for (std::size_t i = 0; i < support.size(); ++i) {
    if (row_aligned({support[i]}).empty()) continue;
    aligned.push_back(support[i]);
    const PointPair& p = original[i];
    report.inlier_pairs.push_back({p.left_x, p.left_y, 1, p.right_x, p.right_y});
  }
  if (static_cast<int>(aligned.size()) < options.min_inliers)
    return Status(ErrorCode::kTooFewMatches,
                  "too few matches: " + std::to_string(report.keypoints_left) + " and " +
                      std::to_string(report.keypoints_right) + " keypoints, " +
                      std::to_string(report.matches) + " matches, " +
                      std::to_string(aligned.size()) + " row-aligned inliers (need " +
                      std::to_string(options.min_inliers) +
                      "): a textureless pair, or two images of different scenes");
  const DisparityRange range = disparity_range_from(aligned, width);
  report.disparity_min = static_cast<float>(range.min);
  report.disparity_max = static_cast<float>(range.max);
  return range;
}

Result<PairDisparities> dense_stage(const Image& first, const Image& second, DisparityRange range,
                                    const EncoderOptions& options, int threads,
                                    EncodeDiagnostics& diagnostics) {
  StageClock clock;
  DenseParameters parameters;
  parameters.max_volume = options.max_full_resolution_volume;
  parameters.threads = threads;
  switch (options.preset) {
    case EncoderPreset::kBest:
      break;
    case EncoderPreset::kBalanced:
      parameters.repair_segments = false;
      break;
    case EncoderPreset::kLive:
      // The same levels as the other presets (a quarter of their volume put inputs of
      // Cones' size on the coarse-first path, 15% bad-1 there against 11.5%; at 1080p with
      // 192 px of disparity every preset matches at a quarter of the size anyway).
      parameters.repair_mismatching = parameters.repair_segments = false;
      parameters.smoothing_radius = 2;
      break;
  }
  PairDisparities disparities = dense_disparities(first, second, range, parameters);
  diagnostics.times.densification += clock.lap();
  return disparities;
}

using DeltaPair = std::pair<DeltaMap, DeltaMap>;

// δ for both original views of a pair that `rectification` turns into a rectified one:
// the dense stage runs on the resampled images, its δ goes back to the original pixels.
Result<DeltaPair> estimate_rectified(const ViewInput& first, const ViewInput& second,
                                     const PairRectification& rectification, const EpipolarFit& fit,
                                     const EncoderOptions& options, int threads,
                                     EncodeDiagnostics& diagnostics) {
  StageClock clock;
  const int w = rectification.width, h = rectification.height;
  const Image a = resample_rectified(first.texture, rectification.to_rectified_first, w, h);
  const Image b = resample_rectified(second.texture, rectification.to_rectified_second, w, h);
  diagnostics.times.densification += clock.lap();
  STEREOCAST_ASSIGN_OR_RETURN(DisparityRange range,
                              support_range(fit.inliers, to_rectified(fit.inliers, rectification),
                                            a.width(), options, diagnostics));
  STEREOCAST_ASSIGN_OR_RETURN(PairDisparities d,
                              dense_stage(a, b, range, options, threads, diagnostics));
  clock.lap();
  const View& ra = rectification.first;
  const View& rb = rectification.second;
  DeltaPair deltas{
      delta_for_original(first.camera.view, rectification.to_rectified_first, ra,
                         delta_from_pair_disparity(ra, d.left, rectification.baseline),
                         rectification.calibrated),
      delta_for_original(second.camera.view, rectification.to_rectified_second, rb,
                         delta_from_pair_disparity(rb, d.right, rectification.baseline),
                         rectification.calibrated)};
  diagnostics.times.conversion += clock.lap();
  return deltas;
}

// Estimated δ for both views of a rectified rig (`first` is the camera on the left). Images
// whose matches do not line up are rectified from the matches (homographies).
Result<DeltaPair> estimate_pair(const ViewInput& first, const ViewInput& second,
                                const RectifiedPair& geometry, const EncoderOptions& options,
                                int threads, EncodeDiagnostics& diagnostics) {
  STEREOCAST_ASSIGN_OR_RETURN(EpipolarFit fit, sparse_matches(first.texture, second.texture,
                                                              options, threads, diagnostics));
  const bool enough = static_cast<int>(fit.inliers.size()) >= options.min_inliers;
  if (enough && !rows_are_aligned(fit)) {
    Result<PairRectification> rectification =
        rectify_uncalibrated(fit.inliers, first.camera.view, second.camera.view);
    if (!rectification.ok())
      return Status(ErrorCode::kUnsupportedInput,
                    "the pair is not rectified (the inliers' rows differ by a median of " +
                        std::to_string(fit.median_row_offset_px) + " px) and " +
                        rectification.status().message());
    diagnostics.notes.push_back(
        "the images are not rectified (the inliers' rows differ by a median of " +
        std::to_string(fit.median_row_offset_px) +
        " px): they were rectified with homographies from the matches "
        "(uncalibrated), and δ is the rectified disparity expressed for the cameras given, "
        "so it is only as metric as those cameras' model");
    return estimate_rectified(first, second, *rectification, fit, options, threads, diagnostics);
  }
  STEREOCAST_ASSIGN_OR_RETURN(
      DisparityRange range,
      support_range(fit.inliers, fit.inliers, first.texture.width(), options, diagnostics));
  STEREOCAST_ASSIGN_OR_RETURN(
      PairDisparities disparities,
      dense_stage(first.texture, second.texture, range, options, threads, diagnostics));
  StageClock clock;
  DeltaPair deltas{
      delta_from_pair_disparity(first.camera.view, disparities.left, geometry.baseline),
      delta_from_pair_disparity(second.camera.view, disparities.right, geometry.baseline)};
  diagnostics.times.conversion += clock.lap();
  return deltas;
}

// δ for both views of a calibrated rig that is not a rectified pair (`first` on the left).
Result<DeltaPair> estimate_calibrated(const ViewInput& first, const ViewInput& second,
                                      const EncoderOptions& options, int threads,
                                      EncodeDiagnostics& diagnostics) {
  Result<PairRectification> rectification =
      rectify_calibrated(first.camera.view, second.camera.view);
  if (!rectification.ok()) return as(ErrorCode::kUnsupportedInput, rectification.status());
  diagnostics.notes.push_back("the rig's cameras '" + first.camera.name + "' and '" +
                              second.camera.name +
                              "' are not a rectified pair: both images were resampled to a "
                              "common orientation (x along the baseline) for matching");
  STEREOCAST_ASSIGN_OR_RETURN(EpipolarFit fit, sparse_matches(first.texture, second.texture,
                                                              options, threads, diagnostics));
  return estimate_rectified(first, second, *rectification, fit, options, threads, diagnostics);
}

// A given map, with its unknown samples filled from the background side.
Result<DeltaMap> given_delta(const ViewInput& input) {
  DeltaMap delta = *input.known_delta;
  if (!fill_unknown_from_background(delta))
    return Status(ErrorCode::kInvalidArgument,
                  "the δ given for '" + input.camera.name + "' has no known sample");
  return delta;
}

}  // namespace

RigCamera default_left_camera(int width, int height) {
  return default_camera("left", width, height, 0.0);
}
RigCamera default_right_camera(int width, int height) {
  return default_camera("right", width, height, 1.0);
}

namespace {

Result<std::vector<ReferenceView>> encode_checked(const ViewInput& left,
                                                  const std::optional<ViewInput>& right,
                                                  const EncoderOptions& options,
                                                  EncodeDiagnostics* diagnostics_out) {
  EncodeDiagnostics local;
  EncodeDiagnostics& diagnostics = diagnostics_out ? *diagnostics_out : local;
  diagnostics = EncodeDiagnostics{};
  if (options.threads < 0 || options.min_inliers < 8)
    return Status(ErrorCode::kInvalidArgument, "threads must be >= 0, min_inliers >= 8");
  const int threads = resolve_thread_count(options.threads);
  STEREOCAST_RETURN_IF_ERROR(check_view(left, "left"));
  if (right) {
    STEREOCAST_RETURN_IF_ERROR(check_view(*right, "right"));
    if (!left.texture.same_size(right->texture))
      return Status(ErrorCode::kSizeMismatch,
                    "left image is " + size_text(left.texture.width(), left.texture.height()) +
                        " but right image is " +
                        size_text(right->texture.width(), right->texture.height()));
    STEREOCAST_RETURN_IF_ERROR(check_unit_budget(left.texture, 2));
    if (!(left.known_delta && right->known_delta))
      STEREOCAST_RETURN_IF_ERROR(check_matchable(left.texture));
  } else if (!left.known_delta) {
    return Status(ErrorCode::kInvalidArgument,
                  "a single view needs its δ, depth or disparity: there is no second image to "
                  "estimate it from");
  }
  std::vector<const ViewInput*> inputs{&left};
  if (right) inputs.push_back(&*right);
  std::vector<std::optional<DeltaMap>> deltas(inputs.size());
  StageClock clock;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (!inputs[i]->known_delta) continue;
    STEREOCAST_ASSIGN_OR_RETURN(DeltaMap given, given_delta(*inputs[i]));
    deltas[i] = std::move(given);
  }
  diagnostics.times.conversion = clock.lap();
  bool swapped = false;  // the sparse stage saw the right image first
  if (right && !(deltas[0] && deltas[1])) {
    Result<RectifiedPair> geometry = rectified_pair(left.camera.view, right->camera.view);
    swapped = geometry.ok() ? !geometry->second_is_right
                            : !second_is_right_of(left.camera.view, right->camera.view);
    const ViewInput& first = swapped ? *right : left;
    const ViewInput& second = swapped ? left : *right;
    auto estimated = geometry.ok()
                         ? estimate_pair(first, second, *geometry, options, threads, diagnostics)
                         : estimate_calibrated(first, second, options, threads, diagnostics);
    if (!estimated.ok()) return estimated.status();
    auto& [first_delta, second_delta] = estimated.value();
    if (swapped) std::swap(first_delta, second_delta);
    if (!deltas[0]) deltas[0] = std::move(first_delta);
    if (!deltas[1]) deltas[1] = std::move(second_delta);
  }
  std::vector<ReferenceView> views;
  for (std::size_t i = 0; i < inputs.size(); ++i)
    views.push_back(reference_of(*inputs[i], std::move(*deltas[i])));
  if (views.size() == 2) {
    for (const SparseCorrespondence& c : diagnostics.matches.inlier_pairs) {
      ReferenceView& first = views[swapped ? 1 : 0];
      ReferenceView& second = views[swapped ? 0 : 1];
      first.correspondences.push_back(
          {c.x, c.y, std::uint16_t(swapped ? 0 : 1), c.other_x, c.other_y});
      second.correspondences.push_back(
          {c.other_x, c.other_y, std::uint16_t(swapped ? 1 : 0), c.x, c.y});
    }
  }
  return views;
}

}  // namespace

namespace {

// `input` seen through its camera's ideal pinhole (spec/rig.md: lenses are undone before
// matching, and the stream carries the ideal cameras); itself for a camera without a lens.
// stereocast-enc undistorts once per sequence with a map it keeps, so what reaches here from
// it has no lens left; a library caller's lens is undone here, its map built per call.
Result<ViewInput> without_lens(const ViewInput& input) {
  if (!input.camera.distortion) return input;
  STEREOCAST_ASSIGN_OR_RETURN(const Undistorter lens, Undistorter::make(input.camera));
  return lens.apply(input);
}

}  // namespace

Result<std::vector<ReferenceView>> encode_frame(const ViewInput& left,
                                                const std::optional<ViewInput>& right,
                                                const EncoderOptions& options,
                                                EncodeDiagnostics* diagnostics) {
  // OpenCV is called throughout the dense stages; its exceptions (and allocation failures)
  // become a Status here rather than escaping to the caller.
  try {
    if (!left.camera.distortion && !(right && right->camera.distortion))
      return encode_checked(left, right, options, diagnostics);
    STEREOCAST_ASSIGN_OR_RETURN(const ViewInput ideal_left, without_lens(left));
    std::optional<ViewInput> ideal_right;
    if (right) {
      STEREOCAST_ASSIGN_OR_RETURN(ideal_right, without_lens(*right));
    }
    return encode_checked(ideal_left, ideal_right, options, diagnostics);
  } catch (const std::bad_alloc&) {
    return Status(ErrorCode::kLimitExceeded, "out of memory while encoding the frame");
  } catch (const std::exception& e) {
    return Status(ErrorCode::kUnsupportedInput, std::string("encoding failed: ") + e.what());
  }
}

}  // namespace stereocast
