// The NAL unit structure of a video-profile picture (spec §13.2), judged from the NAL unit
// headers alone, before any decoder sees the data.
#include "hevc.h"

namespace stereocast::bitstream_internal {
namespace {

enum NalType : int {
  kTrailN = 0,
  kTrailR = 1,
  kIdrWithLeading = 19,
  kIdrNoLeading = 20,
  kVps = 32,
  kSps = 33,
  kPps = 34,
  kAccessUnitDelimiter = 35,
  kPrefixSei = 39,
  kSuffixSei = 40,
};

ParseError bad(std::string message) {
  return {StreamErrorId::kPlaneDecodeFailed, "HEVC data: " + std::move(message)};
}

// Position of the next three-byte start code 00 00 01 at or after `from`, or data.size().
std::size_t next_start_code(std::span<const std::uint8_t> d, std::size_t from) {
  for (std::size_t i = from; i + 2 < d.size(); ++i)
    if (d[i] == 0 && d[i + 1] == 0 && d[i + 2] == 1) return i;
  return d.size();
}

}  // namespace

ParseStatus check_hevc_structure(std::span<const std::uint8_t> data, bool random_access) {
  std::size_t at = next_start_code(data, 0);
  // The stream begins with a start code, possibly after one zero byte (zero_byte).
  if (at > 1 || at == data.size() || (at == 1 && data[0] != 0))
    return bad("does not begin with a start code");
  bool vps = false, sps = false, pps = false;
  int pictures = 0;
  while (at < data.size()) {
    const std::size_t begin = at + 3;
    std::size_t end = next_start_code(data, begin);
    at = end;
    // Trailing zero bytes before the next start code belong to it (trailing_zero_8bits).
    while (end > begin && data[end - 1] == 0) --end;
    if (end - begin < 3) return bad("a NAL unit shorter than 3 bytes");
    const std::uint8_t h0 = data[begin], h1 = data[begin + 1];
    const int type = (h0 >> 1) & 0x3F;
    const int layer = ((h0 & 1) << 5) | (h1 >> 3);
    if ((h0 & 0x80) != 0 || layer != 0 || (h1 & 7) != 1)
      return bad("a NAL unit header that is not layer 0, temporal layer 0");
    if (type < 32) {
      const bool idr = type == kIdrWithLeading || type == kIdrNoLeading;
      const bool trail = type == kTrailN || type == kTrailR;
      if (random_access ? !idr : !trail)
        return bad("slice of NAL type " + std::to_string(type) +
                   (random_access ? " in a random-access unit (IDR only)"
                                  : " outside a random-access unit (TRAIL only)"));
      if (random_access && !(vps && sps && pps))
        return bad("IDR slice before its VPS, SPS and PPS");
      const bool first_slice = (data[begin + 2] & 0x80) != 0;
      if (first_slice ? ++pictures > 1 : pictures == 0)
        return bad(first_slice ? "more than one picture" : "a slice before the picture's first");
    } else if (type == kVps || type == kSps || type == kPps) {
      if (pictures > 0) return bad("a parameter set after the first slice");
      (type == kVps ? vps : type == kSps ? sps : pps) = true;
    } else if (type != kAccessUnitDelimiter && type != kPrefixSei && type != kSuffixSei) {
      return bad("NAL unit type " + std::to_string(type) + " is not allowed");
    }
  }
  if (pictures == 0) return bad("no picture");
  return std::nullopt;
}

}  // namespace stereocast::bitstream_internal
