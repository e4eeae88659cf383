// Parsing one segment (spec §2): a SYNC chunk, an optional stream header, one access unit,
// with the checks in the order of the decoding process (spec §10.1).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "plane_pool.h"
#include "stereocast/bitstream.h"
#include "video_state.h"

namespace stereocast::bitstream_internal {

// What one stream (signature to signature) carries from segment to segment.
struct StreamState {
  std::optional<StreamHeader> header;          // the SHDR in force (spec §4.1)
  std::vector<std::uint8_t> header_payload;    // its payload: repetitions must match it
  std::optional<std::int64_t> last_timestamp;  // of the last unit decoded (spec §5.1)
  bool tuning_in = false;             // joined mid-stream: units before the first SHDR are skipped
  bool keep_pictures = false;         // the reader's choice, for the video state
  std::unique_ptr<VideoState> video;  // the video profile's (spec §13), once its SHDR is in force
  PlanePool* pool = nullptr;          // the reader's: where decoded planes are taken from
};

struct SegmentOutcome {
  enum Kind {
    kUnit,      // `unit` decoded; the segment is `consumed` bytes long
    kNeedMore,  // the segment is not complete in the bytes given (only when not closed)
    kDamaged,   // `error` describes the first violation; resynchronise after the SYNC
    kRefused,   // `error` refuses the stream (its profile, its header beyond the decoder's
                // limits): skip to the next stream start
    kFatal,     // `error` ends decoding (a major version the decoder does not implement)
    kSkipped,   // tuning in: a unit before any stream header, skipped without error
  };
  Kind kind = kNeedMore;
  std::optional<DecodedUnit> unit;
  StreamError error;  // offset relative to the segment's start
  std::size_t consumed = 0;
};

// `bytes` begins with a SYNC chunk (checked by the caller) and holds whatever follows it.
// `closed`: no more bytes will follow; `at` is the segment's offset in the stream, which the
// notes of UnitInfo name (errors stay relative to the segment). A valid SHDR in the segment becomes
// the stream's header in force; the caller records the timestamp of a decoded unit.
SegmentOutcome parse_segment(std::span<const std::uint8_t> bytes, bool closed, StreamState& stream,
                             const ReadLimits& limits, std::uint64_t at = 0);

}  // namespace stereocast::bitstream_internal
