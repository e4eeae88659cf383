// One segment in the order of spec §10.1: the segment head (SYNC, [SHDR], AUHD) bounded only
// by the bytes received, the unit-level checks of the AUHD, then the body, which must be
// present in full before any of its chunks is examined.
#include "segment_parser.h"

#include <algorithm>
#include <new>

#include "chunk.h"
#include "syntax.h"
#include "unit_body.h"

namespace stereocast::bitstream_internal {
namespace {

using Kind = SegmentOutcome::Kind;

SegmentOutcome outcome(Kind kind, StreamErrorId id, std::size_t offset, std::string message) {
  SegmentOutcome o;
  o.kind = kind;
  o.error = {id, offset, std::move(message)};
  return o;
}
SegmentOutcome damaged(const StreamError& e) {
  return outcome(Kind::kDamaged, e.id, e.offset, e.message);
}
SegmentOutcome of_kind(Kind kind) {
  SegmentOutcome o;
  o.kind = kind;
  return o;
}

SegmentOutcome need_more_or_truncated(bool closed, std::size_t offset, const std::string& what) {
  if (!closed) return of_kind(Kind::kNeedMore);
  return outcome(Kind::kDamaged, StreamErrorId::kTruncated, offset, "stream ends inside " + what);
}

// The stream header's own limits against the decoder's: a stream that may carry views
// larger (or more) than this decoder accepts is refused as a whole.
std::optional<std::string> header_beyond_limits(const StreamHeader& h, const ReadLimits& l) {
  if (h.max_width > l.max_width || h.max_height > l.max_height)
    return "stream header allows " + std::to_string(h.max_width) + "x" +
           std::to_string(h.max_height) + " views, the decoder's limit is " +
           std::to_string(l.max_width) + "x" + std::to_string(l.max_height);
  if (h.max_views > l.max_views)
    return "stream header allows " + std::to_string(h.max_views) + " views per unit, the " +
           "decoder's limit is " + std::to_string(l.max_views);
  return std::nullopt;
}

// An SHDR (spec §4.1). With a header in force it must repeat it; else it is checked on its
// own and becomes the header in force.
SegmentOutcome take_stream_header(const RawChunk& c, StreamState& stream,
                                  const ReadLimits& limits) {
  if (stream.header) {
    const std::vector<std::uint8_t>& in_force = stream.header_payload;
    const bool same =
        c.payload.size() >= kStreamHeaderSize &&
        (stream.header->version_minor > 0 || c.payload.size() == kStreamHeaderSize) &&
        std::equal(in_force.begin(), in_force.begin() + kStreamHeaderSize, c.payload.begin());
    if (!same)
      return outcome(Kind::kDamaged, StreamErrorId::kHeaderMismatch, c.offset,
                     "stream header differs from the one in force");
    return of_kind(Kind::kUnit);
  }
  StreamHeader h;
  if (auto e = read_stream_header(c.payload, h)) {
    const Kind kind = e->id == StreamErrorId::kUnsupportedVersion   ? Kind::kFatal
                      : e->id == StreamErrorId::kUnsupportedProfile ? Kind::kRefused
                                                                    : Kind::kDamaged;
    return outcome(kind, e->id, c.offset, e->message);
  }
  if (auto why = header_beyond_limits(h, limits))
    return outcome(Kind::kRefused, StreamErrorId::kLimitExceeded, c.offset, *why);
  stream.header = h;
  stream.header_payload.assign(c.payload.begin(), c.payload.end());
  if (h.profile == kProfileVideo) {
    stream.video = std::make_unique<VideoState>();
    stream.video->keep_pictures = stream.keep_pictures;
  }
  return of_kind(Kind::kUnit);
}

// The checks the AUHD alone decides, in the order of spec §10.1.
SegmentOutcome check_unit_header(const UnitHeader& uh, bool has_stream_header, std::size_t at,
                                 const StreamState& stream, const ReadLimits& limits) {
  if (!stream.header) {
    if (stream.tuning_in) return of_kind(Kind::kSkipped);
    return outcome(Kind::kDamaged, StreamErrorId::kMissingStreamHeader, at,
                   "access unit before any stream header");
  }
  const VideoState* video = stream.video.get();
  if (!video && uh.random_access)
    return outcome(Kind::kDamaged, StreamErrorId::kInvalidField, at,
                   "AUHD random-access flag outside the video profile");
  // The video profile ties the stream header to random-access units (spec §13.1).
  if (video && has_stream_header && !uh.random_access)
    return outcome(Kind::kDamaged, StreamErrorId::kMissingRandomAccess, at,
                   "a stream header with a unit that is not a random-access unit");
  if (video && uh.random_access && !has_stream_header)
    return outcome(Kind::kDamaged, StreamErrorId::kMissingStreamHeader, at,
                   "a random-access unit without its stream header");
  if (uh.view_count > stream.header->max_views)
    return outcome(Kind::kDamaged, StreamErrorId::kExceedsStreamLimits, at,
                   std::to_string(uh.view_count) + " views, the stream header allows " +
                       std::to_string(stream.header->max_views));
  if (uh.body_bytes > limits.max_unit_bytes)
    return outcome(
        Kind::kDamaged, StreamErrorId::kLimitExceeded, at,
        "access unit of " + std::to_string(uh.body_bytes) + " bytes exceeds the decoder's limit");
  if (stream.last_timestamp && uh.timestamp <= *stream.last_timestamp)
    return outcome(Kind::kDamaged, StreamErrorId::kTimestampOutOfOrder, at,
                   "timestamp " + std::to_string(uh.timestamp) + " not after " +
                       std::to_string(*stream.last_timestamp) + ", the last unit's");
  // A unit that is not random-access is predicted from its predecessor (spec §13.1).
  if (video && !uh.random_access && !(video->last_index && *video->last_index + 1 == uh.index))
    return outcome(Kind::kDamaged, StreamErrorId::kReferenceLost, at,
                   "unit " + std::to_string(uh.index) + " is predicted from unit " +
                       std::to_string(uh.index - 1) +
                       ", which was not decoded: lost until the next random-access unit");
  // Each view is one picture sequence of its period (spec §13.1).
  if (video && !uh.random_access && uh.view_count != video->period.size())
    return outcome(Kind::kDamaged, StreamErrorId::kInvalidField, at,
                   std::to_string(uh.view_count) + " views in a period of " +
                       std::to_string(video->period.size()));
  return of_kind(Kind::kUnit);
}

}  // namespace

SegmentOutcome parse_segment(std::span<const std::uint8_t> bytes, bool closed, StreamState& stream,
                             const ReadLimits& limits, std::uint64_t at) {
  DecodedUnit decoded;
  decoded.info.chunks.push_back({0, "SYNC", static_cast<std::uint32_t>(kSyncPayload.size())});
  std::size_t pos = kSyncChunkSize;
  UnitHeader uh;
  bool critical_seen = false;  // the SHDR must be the first critical chunk after the SYNC
  // The head, from the SYNC to the AUHD, bounded only by the bytes received.
  for (;;) {
    RawChunk c;
    ParseError err;
    const Take t = take_chunk(bytes, pos, bytes.size(), false, limits, c, err);
    if (t == Take::kNeedMore) return need_more_or_truncated(closed, pos, "a chunk");
    if (t == Take::kError) return outcome(Kind::kDamaged, err.id, pos, err.message);
    decoded.info.chunks.push_back(info_of(c));
    pos = c.end();
    if (!is_critical(c.type)) continue;  // ancillary chunks may stand anywhere (spec §3.2)
    const bool first_critical = !critical_seen;
    critical_seen = true;
    if (c.type == chunk_type::kStreamHeader && first_critical) {
      SegmentOutcome o = take_stream_header(c, stream, limits);
      if (o.kind != Kind::kUnit) return o;
      decoded.info.has_stream_header = true;
    } else if (c.type == chunk_type::kUnitHeader) {
      if (auto e = read_unit_header(c.payload, uh))
        return outcome(Kind::kDamaged, e->id, c.offset, e->message);
      break;
    } else {
      return outcome(
          Kind::kDamaged,
          is_known(c.type) ? StreamErrorId::kUnexpectedChunk : StreamErrorId::kUnknownCriticalChunk,
          c.offset, "chunk " + type_name(c.type) + " where AUHD is due");
    }
  }
  const std::size_t unit_offset = decoded.info.chunks.back().offset;
  if (SegmentOutcome o =
          check_unit_header(uh, decoded.info.has_stream_header, unit_offset, stream, limits);
      o.kind != Kind::kUnit)
    return o;
  // The body is judged only once all of it is here: a stream ending inside it is truncated,
  // whatever the bytes present hold.
  if (bytes.size() - pos < uh.body_bytes)
    return need_more_or_truncated(closed, unit_offset, "an access unit");
  const std::size_t end = pos + static_cast<std::size_t>(uh.body_bytes);
  UnitBody body(uh, *stream.header, limits, stream.video.get(), at, stream.pool);
  while (pos < end) {  // phase A: every chunk of the body in order; none may cross its end
    RawChunk c;
    ParseError err;
    if (take_chunk(bytes, pos, end, true, limits, c, err) != Take::kOk)
      return outcome(Kind::kDamaged, err.id, pos, err.message);
    decoded.info.chunks.push_back(info_of(c));
    if (auto e = body.accept(c, decoded.info)) return damaged(*e);
    pos = c.end();
  }
  if (!body.complete())
    return outcome(
        Kind::kDamaged, StreamErrorId::kMissingChunk, unit_offset,
        "access unit ends before its " + std::to_string(uh.view_count) + " views are complete");
  try {  // phase B: the planes
    if (auto e = body.decode(decoded)) return damaged(*e);
  } catch (const std::bad_alloc&) {  // within the caller's limits, yet more than the machine has
    return outcome(Kind::kDamaged, StreamErrorId::kLimitExceeded, unit_offset,
                   "not enough memory for the unit's planes");
  }
  decoded.unit.index = uh.index;
  decoded.unit.timestamp = uh.timestamp;
  if (stream.video) stream.video->last_index = uh.index;
  decoded.info.size = end;
  SegmentOutcome o = of_kind(Kind::kUnit);
  o.consumed = end;
  o.unit = std::move(decoded);
  return o;
}

}  // namespace stereocast::bitstream_internal
