// The base view's HEVC track as libavformat is told of it, by both of its writers (the base
// view alone, base_view.cpp, and the whole programme, container_writer.cpp).
#pragma once

#include <cstdint>
#include <span>

#include "stereocast/status.h"

extern "C" {
struct AVCodecParameters;
}

namespace stereocast::bitstream_internal {

// HEVC, 8-bit 4:2:0, BT.709 limited range (spec/bitstream.md §13.4), `width` x `height`
// pictures, and as extradata the VPS, SPS and PPS of `random_access_picture` (Matroska and
// MP4 keep them in the track header as hvcC, which libavformat builds from these).
Status describe_base_view_track(AVCodecParameters* par, int width, int height,
                                std::span<const std::uint8_t> random_access_picture);

}  // namespace stereocast::bitstream_internal
