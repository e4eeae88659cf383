// What a video-profile stream (spec §13) carries from unit to unit: the views of the
// random-access period in force and one HEVC decoder per plane sequence.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "hevc.h"

namespace stereocast::bitstream_internal {

// One view of the random-access unit that opened the period: the units after it must have the
// same sizes and δ mapping (spec §13.1).
struct VideoPeriodView {
  std::uint32_t width = 0, height = 0;
  double delta_offset = 0, delta_step = 0;
};

struct VideoState {
  std::vector<VideoPeriodView> period;
  std::vector<HevcDecoder> texture, delta;  // per view index
  // The last picture of each (2 per view: texture, δ), whose storage the next one reuses.
  std::vector<VideoPicture> pictures;
  // The index of the last unit decoded: a unit that is not random-access is decodable only
  // right after its predecessor (spec §13.1).
  std::optional<std::uint64_t> last_index;
  bool keep_pictures = false;  // copy each decoded picture into UnitInfo (conformance)
};

}  // namespace stereocast::bitstream_internal
