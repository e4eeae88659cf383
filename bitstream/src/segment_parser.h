// Parsing one segment (spec §2): a SYNC chunk, an optional stream header, one access unit.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "stereocast/bitstream.h"

namespace stereocast::bitstream_internal {

struct SegmentOutcome {
  enum Kind {
    kUnit,      // `unit` decoded; the segment is `consumed` bytes long
    kNeedMore,  // the segment is not complete in the bytes given (only when not closed)
    kDamaged,   // `error` describes the first violation; resynchronise after the SYNC
    kFatal,     // `error` makes the whole stream undecodable (version, decoder limits)
    kSkipped,   // tuning in: a unit before any stream header, skipped without error
  };
  Kind kind = kNeedMore;
  std::optional<DecodedUnit> unit;
  StreamError error;  // offset relative to the segment's start
  std::size_t consumed = 0;
};

// `bytes` begins with a SYNC chunk (checked by the caller) and holds whatever follows it.
// `closed`: no more bytes will follow. `header` is the stream header in force; a valid
// SHDR in the segment sets it when it is not yet known.
SegmentOutcome parse_segment(std::span<const std::uint8_t> bytes, bool closed,
                             std::optional<StreamHeader>& header, const ReadLimits& limits,
                             bool tuning_in);

}  // namespace stereocast::bitstream_internal
