// The base view of a video-profile stream (spec/bitstream.md §13.8): view 0's texture as an
// ordinary HEVC video, which players that know nothing of stereocast show.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "stereocast/access_unit.h"
#include "stereocast/status.h"

namespace stereocast {

struct BaseViewPicture {
  std::vector<std::uint8_t> data;  // one HEVC access unit, Annex B byte stream
  std::int64_t timestamp = 0;      // in the stream's time base
  bool random_access = false;
};

struct BaseView {
  TimeBase time_base;
  int width = 0, height = 0;  // of the pictures: the view's, padded (spec §13.4)
  std::vector<BaseViewPicture> pictures;
};

// View 0's texture pictures of the first stream of `bytes`, from its first random-access unit
// on, over the units that decode (a unit lost to damage takes the rest of its period with it,
// so the pictures stay a decodable HEVC stream). kUnsupportedFormat for a stream of another
// profile (an intra stream has no ordinary base view), kCorruptStream when no unit decodes.
Result<BaseView> base_view_of(std::span<const std::uint8_t> bytes);

// Writes `view` to `path`, the container chosen by its extension: .hevc, .h265 or .265 (the
// raw elementary stream), or .mkv, .mp4, .ts through libavformat, with the units' timestamps.
// kInvalidArgument for another extension, kIoError naming the path when it cannot be written.
Status write_base_view(const BaseView& view, const std::string& path);

}  // namespace stereocast
