#include <iterator>

#include "stereocast/bitstream.h"

namespace stereocast {

// Indexed by StreamErrorId: the order of the enumerators.
constexpr std::string_view kErrorNames[] = {
    "bad_signature",          "missing_sync",        "truncated",
    "chunk_crc_mismatch",     "chunk_overruns_unit", "bad_chunk_length",
    "unknown_critical_chunk", "unexpected_chunk",    "missing_chunk",
    "unsupported_version",    "unsupported_profile", "missing_stream_header",
    "header_mismatch",        "limit_exceeded",      "decoded_size_exceeded",
    "exceeds_stream_limits",  "invalid_field",       "invalid_camera",
    "invalid_placement",      "plane_decode_failed", "timestamp_out_of_order",
    "missing_random_access",  "reference_lost",      "invalid_delta_mapping",
};
static_assert(std::size(kErrorNames) ==
              static_cast<std::size_t>(StreamErrorId::kInvalidDeltaMapping) + 1);

std::string_view stream_error_name(StreamErrorId id) {
  return kErrorNames[static_cast<std::size_t>(id)];
}

bool operator==(const StreamHeader& a, const StreamHeader& b) {
  return a.version_major == b.version_major && a.version_minor == b.version_minor &&
         a.profile == b.profile && a.time_base.numerator == b.time_base.numerator &&
         a.time_base.denominator == b.time_base.denominator && a.max_width == b.max_width &&
         a.max_height == b.max_height && a.max_views == b.max_views;
}

Result<DecodedStream> read_stream(std::span<const std::uint8_t> bytes, const ReadLimits& limits,
                                  bool keep_pictures) {
  StreamReader reader(limits, StartMode::kStreamStart);
  reader.keep_pictures(keep_pictures);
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
    const ErrorCode code = e.id == StreamErrorId::kUnsupportedVersion
                               ? ErrorCode::kUnsupportedVersion
                           : e.id == StreamErrorId::kLimitExceeded ? ErrorCode::kLimitExceeded
                                                                   : ErrorCode::kCorruptStream;
    return Status(code, std::string(stream_error_name(e.id)) + " at byte " +
                            std::to_string(e.offset) + ": " + e.message);
  }
  return out;
}

}  // namespace stereocast
