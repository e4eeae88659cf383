#include "enc_video_options.h"

#include <cmath>

#include "finite_option.h"

namespace stereocast::tools {

void add_video_options(CLI::App& app, VideoFlags& f) {
  auto* rate = app.add_option("--bitrate", f.bitrate,
                              "video profile at this rate for the whole stream, bit/s with k, M "
                              "or G (8M, 1500k, 2.5M)");
  auto* quality = app.add_option("--quality", f.quality,
                                 "video profile at constant quality, 0..51 (x265's CRF: lower "
                                 "is better; 28 is its default)")
                      ->check(finite_in(0, 51));
  rate->excludes(quality);
  app.add_option("--gop", f.gop_seconds,
                 "seconds between random-access units (default 1; 0 = every unit)")
      ->check(finite_in(0, 3600));
  app.add_option("--video-preset", f.preset,
                 "x265 speed preset: ultrafast .. veryslow (default medium)");
  app.add_option("--delta-share", f.delta_share,
                 "share of the video bits for δ under --bitrate (default 0.12)")
      ->check(finite_in(0.01, 0.9));
}

std::optional<double> parse_bit_rate(const std::string& text) {
  if (text.empty()) return std::nullopt;
  double scale = 1;
  std::string number = text;
  switch (text.back()) {
    case 'k':
      scale = 1e3;
      break;
    case 'M':
      scale = 1e6;
      break;
    case 'G':
      scale = 1e9;
      break;
    default:
      break;
  }
  if (scale != 1) number.pop_back();
  try {
    std::size_t used = 0;
    const double v = std::stod(number, &used);
    if (used != number.size() || !std::isfinite(v) || !(v > 0)) return std::nullopt;
    return v * scale;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

Result<std::optional<VideoOptions>> video_options_from(const VideoFlags& f, double frame_rate) {
  const bool video = !f.bitrate.empty() || f.quality.has_value();
  if (!video) {
    if (f.gop_seconds || f.delta_share || !f.preset.empty())
      return Status{ErrorCode::kInvalidArgument,
                    "--gop, --video-preset and --delta-share need --bitrate or --quality"};
    return std::optional<VideoOptions>();
  }
  VideoOptions v;
  v.frame_rate = frame_rate;
  if (!f.bitrate.empty()) {
    const std::optional<double> rate = parse_bit_rate(f.bitrate);
    if (!rate || *rate > 1e10)
      return Status{ErrorCode::kInvalidArgument,
                    "--bitrate " + f.bitrate +
                        ": not a positive rate up to 10G (bit/s, with k, M or G: 8M, 1500k)"};
    v.bitrate = *rate;
  }
  if (f.quality) v.quality = *f.quality;
  if (f.gop_seconds) v.gop_seconds = *f.gop_seconds;
  if (f.delta_share) v.delta_share = *f.delta_share;
  if (!f.preset.empty()) v.preset = f.preset;
  return std::optional<VideoOptions>(v);
}

}  // namespace stereocast::tools
