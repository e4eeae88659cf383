// stereocast-enc's video-profile flags (--bitrate, --quality, --gop, --video-preset,
// --delta-share): either of the first two selects the video profile (spec/bitstream.md §13).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "stereocast/bitstream.h"

namespace stereocast::tools {

struct VideoFlags {
  std::string bitrate;  // "8M", "1500k", "2.5M" or bits/s
  std::optional<double> quality, gop_seconds, delta_share;
  std::string preset;
};

void add_video_options(CLI::App& app, VideoFlags& flags);

// A rate with an SI suffix (k = 10³, M = 10⁶, G = 10⁹; decimals allowed) in bits/s; nothing
// for text that is not one, or is not positive and finite.
std::optional<double> parse_bit_rate(const std::string& text);

// The video options the flags ask for at `frame_rate` units/s (nothing without --bitrate or
// --quality); kInvalidArgument naming the flag for a value it cannot take.
Result<std::optional<VideoOptions>> video_options_from(const VideoFlags& flags, double frame_rate);

}  // namespace stereocast::tools
