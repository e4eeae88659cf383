#include "stereocast/bitstream.h"

namespace stereocast {

bool operator==(const StreamHeader& a, const StreamHeader& b) {
  return a.version_major == b.version_major && a.version_minor == b.version_minor &&
         a.profile == b.profile && a.time_base.numerator == b.time_base.numerator &&
         a.time_base.denominator == b.time_base.denominator && a.max_width == b.max_width &&
         a.max_height == b.max_height && a.max_views == b.max_views;
}

Result<DecodedStream> read_stream(std::span<const std::uint8_t> bytes, const ReadLimits& limits) {
  StreamReader reader(limits, StartMode::kStreamStart);
  reader.push(bytes);
  reader.close();
  DecodedStream out;
  while (std::optional<DecodedUnit> u = reader.next()) {
    if (!out.header) out.header = reader.header();
    out.units.push_back(std::move(u->unit));
    out.unit_info.push_back(std::move(u->info));
  }
  if (!out.header) out.header = reader.header();
  out.errors = reader.errors();
  if (out.units.empty()) {
    if (out.errors.empty())
      return Status(ErrorCode::kCorruptStream, "the stream holds no access unit");
    const StreamError& e = out.errors.front();
    const ErrorCode code = e.id == stream_error::kUnsupportedVersion
                               ? ErrorCode::kUnsupportedVersion
                           : e.id == stream_error::kLimitExceeded ? ErrorCode::kLimitExceeded
                                                                  : ErrorCode::kCorruptStream;
    return Status(code, e.id + " at byte " + std::to_string(e.offset) + ": " + e.message);
  }
  return out;
}

}  // namespace stereocast
