// A flat parser following spec §2 and §5: chunk by chunk, every length checked against the
// bytes present and the unit's declared end before it is used; planes are allocated only
// after the whole unit's structure (every CRC, every size against the limits) is valid.
#include "segment_parser.h"

#include <new>

#include "chunk.h"
#include "plane_coding.h"
#include "syntax.h"

namespace stereocast::bitstream_internal {
namespace {

using Kind = SegmentOutcome::Kind;

SegmentOutcome outcome(Kind kind, StreamErrorId id, std::size_t offset, std::string message) {
  SegmentOutcome o;
  o.kind = kind;
  o.error = {id, offset, std::move(message)};
  return o;
}

// Not an error: go on (or, from parse_segment, the unit is complete).
SegmentOutcome proceed() {
  SegmentOutcome o;
  o.kind = Kind::kUnit;
  return o;
}
SegmentOutcome skipped() {
  SegmentOutcome o;
  o.kind = Kind::kSkipped;
  return o;
}

enum class Take { kOk, kNeedMore, kError };

// Reads the chunk at `pos`; it must end by `end`. Past `end`: kNeedMore when `end` is merely
// where the received bytes stop (`end_is_hard` false), an error when it is the unit's end.
Take take_chunk(std::span<const std::uint8_t> bytes, std::size_t pos, std::size_t end,
                bool end_is_hard, const ReadLimits& limits, RawChunk& out, SegmentOutcome& err) {
  if (end - pos < 8) {
    if (!end_is_hard) return Take::kNeedMore;
    err = outcome(Kind::kDamaged, StreamErrorId::kChunkOverrunsUnit, pos,
                  "chunk header crosses the end of the access unit");
    return Take::kError;
  }
  const std::uint32_t length = static_cast<std::uint32_t>(bytes[pos]) << 24 |
                               static_cast<std::uint32_t>(bytes[pos + 1]) << 16 |
                               static_cast<std::uint32_t>(bytes[pos + 2]) << 8 | bytes[pos + 3];
  std::copy(bytes.begin() + static_cast<std::ptrdiff_t>(pos + 4),
            bytes.begin() + static_cast<std::ptrdiff_t>(pos + 8), out.type.begin());
  if (length > limits.max_chunk_bytes) {
    err = outcome(Kind::kDamaged, StreamErrorId::kLimitExceeded, pos,
                  "chunk " + type_name(out.type) + " of " + std::to_string(length) +
                      " bytes exceeds the decoder's limit of " +
                      std::to_string(limits.max_chunk_bytes));
    return Take::kError;
  }
  // pos <= end, so end - pos does not wrap; compare without forming pos + length.
  if (end - pos < kChunkOverhead || end - pos - kChunkOverhead < length) {
    if (!end_is_hard) return Take::kNeedMore;
    err = outcome(Kind::kDamaged, StreamErrorId::kChunkOverrunsUnit, pos,
                  "chunk " + type_name(out.type) + " of " + std::to_string(length) +
                      " bytes runs past the end of its access unit");
    return Take::kError;
  }
  out.offset = pos;
  out.payload = bytes.subspan(pos + 8, length);
  const std::size_t c = pos + 8 + length;
  out.stored_crc = static_cast<std::uint32_t>(bytes[c]) << 24 |
                   static_cast<std::uint32_t>(bytes[c + 1]) << 16 |
                   static_cast<std::uint32_t>(bytes[c + 2]) << 8 | bytes[c + 3];
  if (!out.crc_ok()) {
    err = outcome(Kind::kDamaged, StreamErrorId::kChunkCrcMismatch, pos,
                  "chunk " + type_name(out.type) + " fails its CRC");
    return Take::kError;
  }
  return Take::kOk;
}

ChunkInfo info_of(const RawChunk& c) {
  return {c.offset, type_name(c.type), static_cast<std::uint32_t>(c.payload.size())};
}

bool is_known(const ChunkType& t) {
  using namespace chunk_type;
  for (const ChunkType& k :
       {kSync, kStreamHeader, kUnitHeader, kPlacement, kView, kTexture, kDelta, kCorrespondences})
    if (t == k) return true;
  return false;
}

// Size checks a VIEW must pass before any of its planes is allocated.
SegmentOutcome check_view_size(const ViewHeader& v, const StreamHeader& h, const ReadLimits& limits,
                               std::size_t offset) {
  const std::string size = std::to_string(v.width) + "x" + std::to_string(v.height);
  if (v.width > static_cast<std::uint32_t>(h.max_width) ||
      v.height > static_cast<std::uint32_t>(h.max_height))
    return outcome(Kind::kDamaged, StreamErrorId::kExceedsStreamLimits, offset,
                   "view " + std::to_string(v.view_index) + " is " + size +
                       ", beyond the stream header's maximum " + std::to_string(h.max_width) + "x" +
                       std::to_string(h.max_height));
  if (v.width > static_cast<std::uint32_t>(limits.max_width) ||
      v.height > static_cast<std::uint32_t>(limits.max_height))
    return outcome(
        Kind::kDamaged, StreamErrorId::kLimitExceeded, offset,
        "view " + std::to_string(v.view_index) + " is " + size + ", beyond the decoder's limit");
  return proceed();
}

// The chunks of one view, in stream order.
struct ViewChunks {
  ViewHeader header;
  std::optional<View> view;
  std::size_t texture_offset = 0, delta_offset = 0;
  TexturePlaneHeader texture;
  std::span<const std::uint8_t> texture_data;
  std::uint64_t texture_bytes = 0, delta_bytes = 0;
  DeltaPlaneHeader delta;
  std::span<const std::uint8_t> delta_data;
  std::vector<SparseCorrespondence> correspondences;
  bool has_correspondences = false;
};

}  // namespace

namespace {

// width, height < 2^31 (VIEW syntax), so the product fits in 64 bits.
std::uint64_t samples(const ViewHeader& h) { return std::uint64_t{h.width} * h.height; }

// Where the body parser is in the order of spec §5: [PLAC] (VIEW TXTR DLTA [corr])×n.
enum class Expect { kPlacement, kView, kTexture, kDelta, kAfterDelta };

struct BodyParser {
  const UnitHeader& unit;
  const StreamHeader& header;
  const ReadLimits& limits;
  Expect expect;
  std::optional<Placement> placement;
  std::vector<ViewChunks> views;

  BodyParser(const UnitHeader& u, const StreamHeader& h, const ReadLimits& l)
      : unit(u),
        header(h),
        limits(l),
        expect(u.has_placement ? Expect::kPlacement : Expect::kView) {}

  SegmentOutcome field_error(const ParseError& e, std::size_t offset) {
    return outcome(Kind::kDamaged, e.id, offset, e.message);
  }

  // Takes one CRC-checked chunk of the body. Returns kUnit to go on.
  SegmentOutcome accept(const RawChunk& c) {
    using namespace chunk_type;
    const auto unexpected = [&] {
      return outcome(Kind::kDamaged, StreamErrorId::kUnexpectedChunk, c.offset,
                     "chunk " + type_name(c.type) + " out of order in the access unit");
    };
    if (!is_known(c.type)) {
      if (!is_critical(c.type)) return proceed();  // ancillary: skipped
      return outcome(Kind::kDamaged, StreamErrorId::kUnknownCriticalChunk, c.offset,
                     "unknown critical chunk " + type_name(c.type));
    }
    if (c.type == kPlacement) {
      if (expect != Expect::kPlacement) return unexpected();
      Placement p;
      if (auto e = read_placement(c.payload, p)) return field_error(*e, c.offset);
      placement = p;
      expect = Expect::kView;
    } else if (c.type == kView) {
      if (!(expect == Expect::kView ||
            (expect == Expect::kAfterDelta && views.size() < unit.view_count)))
        return unexpected();
      ViewChunks v;
      if (auto e = read_view_header(c.payload, v.header)) return field_error(*e, c.offset);
      if (v.header.view_index != views.size())
        return outcome(Kind::kDamaged, StreamErrorId::kInvalidField, c.offset,
                       "VIEW index " + std::to_string(v.header.view_index) + " where " +
                           std::to_string(views.size()) + " is due");
      SegmentOutcome size = check_view_size(v.header, header, limits, c.offset);
      if (size.kind != Kind::kUnit) return size;
      const auto& h = v.header;
      Result<View> view = View::from_uvo({h.C[0], h.C[1], h.C[2]}, {h.U[0], h.U[1], h.U[2]},
                                         {h.V[0], h.V[1], h.V[2]}, {h.O[0], h.O[1], h.O[2]},
                                         static_cast<int>(h.width), static_cast<int>(h.height));
      if (!view.ok())
        return outcome(Kind::kDamaged, StreamErrorId::kInvalidCamera, c.offset,
                       "view " + std::to_string(h.view_index) + ": " + view.status().message());
      v.view = *view;
      views.push_back(std::move(v));
      expect = Expect::kTexture;
    } else if (c.type == kTexture) {
      if (expect != Expect::kTexture) return unexpected();
      ViewChunks& v = views.back();
      if (auto e = read_texture_plane(c.payload, v.texture, v.texture_data))
        return field_error(*e, c.offset);
      if (v.texture.coding == TextureCoding::kLossless)
        if (auto e = check_zstd_frame(v.texture_data, texture_raw_bytes(samples(v.header))))
          return field_error(*e, c.offset);
      v.texture_offset = c.offset;
      v.texture_bytes = c.payload.size();
      expect = Expect::kDelta;
    } else if (c.type == kDelta) {
      if (expect != Expect::kDelta) return unexpected();
      ViewChunks& v = views.back();
      if (auto e = read_delta_plane(c.payload, v.delta, v.delta_data))
        return field_error(*e, c.offset);
      if (auto e = check_zstd_frame(v.delta_data, delta_raw_bytes(samples(v.header))))
        return field_error(*e, c.offset);
      v.delta_offset = c.offset;
      v.delta_bytes = c.payload.size();
      expect = Expect::kAfterDelta;
    } else if (c.type == kCorrespondences) {
      if (expect != Expect::kAfterDelta || views.back().has_correspondences) return unexpected();
      ViewChunks& v = views.back();
      if (auto e = read_correspondences(c.payload, v.correspondences))
        return field_error(*e, c.offset);
      for (const auto& k : v.correspondences)
        if (k.other_view >= unit.view_count)
          return outcome(Kind::kDamaged, StreamErrorId::kInvalidField, c.offset,
                         "corr names view " + std::to_string(k.other_view) + " of " +
                             std::to_string(unit.view_count));
      v.has_correspondences = true;
    } else {
      return unexpected();  // SYNC, SHDR or AUHD inside a unit body
    }
    return proceed();
  }

  bool complete() const { return expect == Expect::kAfterDelta && views.size() == unit.view_count; }
};

// Allocates and decodes the planes of a structurally valid unit.
SegmentOutcome decode_views(const BodyParser& body, DecodedUnit& out) {
  for (const ViewChunks& v : body.views) {
    const View& view = *v.view;
    ReferenceView rv{v.header.name, view, Image(view.width(), view.height(), 3),
                     DeltaMap(view.width(), view.height()), v.correspondences};
    ParseStatus e = v.texture.coding == TextureCoding::kJpeg
                        ? decode_texture_jpeg(v.texture_data, rv.texture)
                        : decode_texture_lossless(v.texture_data, v.texture, rv.texture);
    if (e) return outcome(Kind::kDamaged, e->id, v.texture_offset, "TXTR: " + e->message);
    ViewCodingInfo info;
    e = decode_delta(v.delta_data, v.delta, rv.delta, info.unknown_samples);
    if (e) return outcome(Kind::kDamaged, e->id, v.delta_offset, "DLTA: " + e->message);
    info.texture_coding = v.texture.coding;
    info.texture_predictor = v.texture.predictor;
    info.texture_subtract_green = v.texture.subtract_green;
    info.texture_bytes = v.texture_bytes;
    info.delta_predictor = v.delta.predictor;
    info.delta_bytes = v.delta_bytes;
    info.delta_offset = v.delta.offset;
    info.delta_step = v.delta.step;
    out.unit.views.push_back(std::move(rv));
    out.info.views.push_back(info);
  }
  out.unit.placement = body.placement;
  return proceed();
}

}  // namespace

namespace {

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

SegmentOutcome need_more_or_truncated(bool closed, std::size_t offset, const std::string& what) {
  if (!closed) return SegmentOutcome{};
  return outcome(Kind::kDamaged, StreamErrorId::kTruncated, offset, "stream ends inside " + what);
}

// Checks a stream header chunk and makes it the header in force.
SegmentOutcome take_stream_header(const RawChunk& c, std::optional<StreamHeader>& header,
                                  const ReadLimits& limits) {
  StreamHeader h;
  if (auto e = read_stream_header(c.payload, h)) {
    const bool fatal = e->id == StreamErrorId::kUnsupportedVersion;
    return outcome(fatal ? Kind::kFatal : Kind::kDamaged, e->id, c.offset, e->message);
  }
  if (auto why = header_beyond_limits(h, limits))
    return outcome(Kind::kFatal, StreamErrorId::kLimitExceeded, c.offset, *why);
  if (header && !(*header == h))
    return outcome(Kind::kDamaged, StreamErrorId::kHeaderMismatch, c.offset,
                   "stream header differs from the one in force");
  header = h;
  return proceed();
}

}  // namespace

SegmentOutcome parse_segment(std::span<const std::uint8_t> bytes, bool closed,
                             std::optional<StreamHeader>& header, const ReadLimits& limits,
                             bool tuning_in) {
  DecodedUnit decoded;
  decoded.info.chunks.push_back({0, "SYNC", static_cast<std::uint32_t>(kSyncPayload.size())});
  std::size_t pos = kSyncChunkSize;
  UnitHeader uh;
  // Phase 1: from the SYNC to the AUHD, bounded only by the bytes received.
  for (;;) {
    RawChunk c;
    SegmentOutcome err;
    const Take t = take_chunk(bytes, pos, bytes.size(), false, limits, c, err);
    if (t == Take::kNeedMore) return need_more_or_truncated(closed, pos, "a chunk");
    if (t == Take::kError) return err;
    decoded.info.chunks.push_back(info_of(c));
    pos = c.end();
    if (c.type == chunk_type::kStreamHeader && decoded.info.chunks.size() == 2) {
      SegmentOutcome o = take_stream_header(c, header, limits);
      if (o.kind != Kind::kUnit) return o;
      decoded.info.has_stream_header = true;
    } else if (c.type == chunk_type::kUnitHeader) {
      if (auto e = read_unit_header(c.payload, uh))
        return outcome(Kind::kDamaged, e->id, c.offset, e->message);
      break;
    } else if (is_known(c.type) || is_critical(c.type)) {
      return outcome(
          Kind::kDamaged,
          is_known(c.type) ? StreamErrorId::kUnexpectedChunk : StreamErrorId::kUnknownCriticalChunk,
          c.offset, "chunk " + type_name(c.type) + " where AUHD is due");
    }
  }
  const std::size_t unit_offset = decoded.info.chunks.back().offset;
  if (!header) {
    if (tuning_in) return skipped();
    return outcome(Kind::kDamaged, StreamErrorId::kMissingStreamHeader, unit_offset,
                   "access unit before any stream header");
  }
  if (uh.view_count > header->max_views)
    return outcome(Kind::kDamaged, StreamErrorId::kExceedsStreamLimits, unit_offset,
                   std::to_string(uh.view_count) + " views, the stream header allows " +
                       std::to_string(header->max_views));
  if (uh.body_bytes > limits.max_unit_bytes)
    return outcome(
        Kind::kDamaged, StreamErrorId::kLimitExceeded, unit_offset,
        "access unit of " + std::to_string(uh.body_bytes) + " bytes exceeds the decoder's limit");
  if (bytes.size() - pos < uh.body_bytes)
    return need_more_or_truncated(closed, unit_offset, "an access unit");
  const std::size_t end = pos + static_cast<std::size_t>(uh.body_bytes);
  // Phase 2: the body, which lies entirely in `bytes`; no chunk may cross its end.
  BodyParser body(uh, *header, limits);
  while (pos < end) {
    RawChunk c;
    SegmentOutcome err;
    if (take_chunk(bytes, pos, end, true, limits, c, err) != Take::kOk) return err;
    decoded.info.chunks.push_back(info_of(c));
    SegmentOutcome o = body.accept(c);
    if (o.kind != Kind::kUnit) return o;
    pos = c.end();
  }
  if (!body.complete())
    return outcome(
        Kind::kDamaged, StreamErrorId::kMissingChunk, unit_offset,
        "access unit ends before its " + std::to_string(uh.view_count) + " views are complete");
  SegmentOutcome o;
  try {
    o = decode_views(body, decoded);
  } catch (const std::bad_alloc&) {  // within the caller's limits, yet more than the machine has
    return outcome(Kind::kDamaged, StreamErrorId::kLimitExceeded, unit_offset,
                   "not enough memory for the unit's planes");
  }
  if (o.kind != Kind::kUnit) return o;
  decoded.unit.index = uh.index;
  decoded.unit.timestamp = uh.timestamp;
  decoded.info.size = end;
  o.consumed = end;
  o.unit = std::move(decoded);
  return o;
}

}  // namespace stereocast::bitstream_internal
