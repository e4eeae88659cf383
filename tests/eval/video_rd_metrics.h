// The measures of stereocast-eval-video-rd: quality of a synthesised view against its true
// view, the δ error a stream's coding leaves, and the Bjøntegaard rate difference of two
// rate–distortion curves.
#pragma once

#include <optional>
#include <vector>

#include "stereocast/image.h"

namespace stereocast::eval {

// The border eval_views leaves out of its "interior" figures: the views beside the pair see
// past the references' edges there, and every coding sees the same missing strip.
inline constexpr int kInteriorBorder = 16;

// Interior PSNR (8-bit peak; 99 dB when identical) and mean SSIM (Wang et al. 2004: 11x11
// Gaussian window, σ = 1.5, K1 = 0.01, K2 = 0.03, averaged over the channels). SSIM is
// skipped (0) when `with_ssim` is false: at 1080p it costs more than the synthesis.
struct ViewQuality {
  double psnr = 0, ssim = 0;
};
ViewQuality interior_quality(const Image& test, const Image& truth, bool with_ssim);

// |decoded − input| over the samples the input knows (not NaN), scaled by `px_per_delta` (the
// classic disparity one unit of δ makes: baseline / |U|). A decoded sample that is unknown
// where the input knew it counts in `lost`.
struct DeltaError {
  double sum_px = 0, max_px = 0;
  long samples = 0, lost = 0;
  void add(const DeltaMap& decoded, const DeltaMap& input, double px_per_delta);
  double mean_px() const { return samples > 0 ? sum_px / double(samples) : 0; }
};

// One rate–distortion point.
struct RatePoint {
  double rate = 0;     // any unit, the same for both curves; > 0
  double quality = 0;  // dB
};

// Bjøntegaard delta rate of `test` against `anchor` in percent (negative: `test` needs fewer
// bits for the same quality), by the classic method (VCEG-M33): log10(rate) fitted as a cubic
// in quality by least squares on each curve, the difference of the fits averaged over the
// quality range both curves cover. Nothing when either curve has fewer than 4 points or the
// ranges do not overlap.
std::optional<double> bd_rate(std::vector<RatePoint> anchor, std::vector<RatePoint> test);

// The quality of `curve` at `rate`, linearly interpolated in log rate between its neighbours;
// nothing outside the curve's range.
std::optional<double> quality_at_rate(std::vector<RatePoint> curve, double rate);

}  // namespace stereocast::eval
