// The incremental reader: buffers input, finds stream starts and segments (spec §2) and
// resynchronises after damage (spec §3.3).
#include <algorithm>

#include "chunk.h"
#include "segment_parser.h"
#include "stereocast/bitstream.h"

namespace stereocast {

using namespace bitstream_internal;

struct StreamReader::Impl {
  ReadLimits limits;
  // kSignature: at the very start of the input. kBoundary: where a segment, a new stream's
  // signature or the end may come. kScan: searching for a SYNC (or a stream start) after
  // damage or when tuning in. kSkipStream: searching for a stream start only, the stream in
  // force being refused.
  enum class State { kSignature, kBoundary, kScan, kSkipStream, kDead } state;
  std::vector<std::uint8_t> buffer;
  std::size_t pos = 0;     // into buffer
  std::uint64_t base = 0;  // stream offset of buffer[0]
  bool closed = false;
  StreamState stream;
  PlanePool pool;
  std::uint64_t stream_count = 0;  // the index of the stream in force (UnitInfo::stream)
  std::vector<StreamError> errors;

  Impl(ReadLimits l, StartMode m)
      : limits(l), state(m == StartMode::kStreamStart ? State::kSignature : State::kScan) {
    stream.tuning_in = m == StartMode::kMidStream;
    stream.pool = &pool;
  }

  std::size_t available() const { return buffer.size() - pos; }
  const std::uint8_t* here() const { return buffer.data() + pos; }
  void report(StreamErrorId id, std::uint64_t offset, std::string message) {
    errors.push_back({id, offset, std::move(message)});
  }
  // Drops consumed bytes once they are the larger part of the buffer (amortised O(1) per byte).
  void compact() {
    if (pos > 4096 && pos * 2 > buffer.size()) {
      buffer.erase(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(pos));
      base += pos;
      pos = 0;
    }
  }
  // How many of the first bytes at pos agree with `pattern` (at most its size).
  template <typename Pattern>
  std::size_t matching(const Pattern& pattern) const {
    const std::size_t n = std::min(available(), pattern.size());
    return std::equal(here(), here() + n, pattern.begin()) ? n : 0;
  }
  bool keep_pictures = false;
  // Nothing of the stream in force carries over (spec §2.2).
  void reset_stream() {
    stream = StreamState{};
    stream.keep_pictures = keep_pictures;
    stream.pool = &pool;
  }
  // A signature met where a stream may start (spec §2.2): a new stream with nothing in force.
  void start_stream() {
    if (base + pos > 0) ++stream_count;  // the input's first byte starts stream 0
    pos += kSignatureSize;
    reset_stream();
    state = State::kBoundary;
  }

  // Each step either produces a unit, consumes bytes, or returns false (needs more input).
  bool step(std::optional<DecodedUnit>& out);
  bool step_signature();
  bool step_scan(bool stream_start_only);
  bool step_boundary(std::optional<DecodedUnit>& out);
};

bool StreamReader::Impl::step_signature() {
  if (available() < kSignatureSize) {
    if (!closed) return false;
    report(StreamErrorId::kBadSignature, base + pos, "stream shorter than its signature");
    state = State::kDead;
    return true;
  }
  if (matching(kSignature) != kSignatureSize) {
    report(StreamErrorId::kBadSignature, base + pos, "not a stereocast stream (no signature)");
    state = State::kScan;
    return true;
  }
  pos += kSignatureSize;
  state = State::kBoundary;
  return true;
}

// The next SYNC pattern; one directly after a signature starts a new stream (spec §3.3).
bool StreamReader::Impl::step_scan(bool stream_start_only) {
  const auto& sync = sync_chunk_bytes();
  for (std::size_t from = pos;;) {
    const auto found = std::search(buffer.begin() + static_cast<std::ptrdiff_t>(from), buffer.end(),
                                   sync.begin(), sync.end());
    if (found == buffer.end()) break;
    const std::size_t at = static_cast<std::size_t>(found - buffer.begin());
    if (at - pos >= kSignatureSize &&
        std::equal(kSignature.begin(), kSignature.end(),
                   buffer.begin() + static_cast<std::ptrdiff_t>(at - kSignatureSize))) {
      pos = at - kSignatureSize;
      start_stream();
      return true;
    }
    if (!stream_start_only) {
      pos = at;
      state = State::kBoundary;
      return true;
    }
    from = at + 1;
  }
  // Keep the bytes that may begin a signature and SYNC still arriving.
  const std::size_t keep = kSignatureSize + sync.size() - 1;
  if (available() > keep) pos = buffer.size() - keep;
  if (closed) {
    pos = buffer.size();
    state = State::kDead;
    return true;
  }
  return false;
}

bool StreamReader::Impl::step_boundary(std::optional<DecodedUnit>& out) {
  if (available() == 0) {
    if (closed) state = State::kDead;
    return closed;
  }
  const auto& sync = sync_chunk_bytes();
  if (matching(sync) < sync.size()) {
    if (matching(kSignature) == kSignatureSize) {
      start_stream();
      return true;
    }
    const bool prefix = matching(sync) > 0 || matching(kSignature) > 0;
    if (prefix && !closed) return false;  // a SYNC or a signature still arriving
    report(prefix ? StreamErrorId::kTruncated : StreamErrorId::kMissingSync, base + pos,
           prefix ? "stream ends inside a SYNC chunk or signature"
                  : "no SYNC chunk where a segment must begin");
    if (prefix) pos = buffer.size();
    state = State::kScan;
    return true;
  }
  const std::span<const std::uint8_t> bytes(here(), available());
  SegmentOutcome o = parse_segment(bytes, closed, stream, limits, base + pos);
  switch (o.kind) {
    case SegmentOutcome::kNeedMore:
      return false;
    case SegmentOutcome::kUnit:
      o.unit->info.stream = stream_count;
      o.unit->info.offset = base + pos;
      for (ChunkInfo& c : o.unit->info.chunks) c.offset += base + pos;
      stream.last_timestamp = o.unit->unit.timestamp;
      out = std::move(o.unit);
      pos += o.consumed;
      return true;
    case SegmentOutcome::kFatal:
      report(o.error.id, base + pos + o.error.offset, o.error.message);
      state = State::kDead;
      return true;
    case SegmentOutcome::kRefused:
      report(o.error.id, base + pos + o.error.offset, o.error.message);
      reset_stream();
      pos += 1;
      state = State::kSkipStream;
      return true;
    case SegmentOutcome::kDamaged:
      report(o.error.id, base + pos + o.error.offset, o.error.message);
      [[fallthrough]];
    case SegmentOutcome::kSkipped:
      pos += 1;  // past this SYNC: the next one starts the next segment
      state = State::kScan;
      return true;
  }
  return false;
}

bool StreamReader::Impl::step(std::optional<DecodedUnit>& out) {
  compact();
  switch (state) {
    case State::kSignature:
      return step_signature();
    case State::kScan:
      return step_scan(false);
    case State::kSkipStream:
      return step_scan(true);
    case State::kBoundary:
      return step_boundary(out);
    case State::kDead:
      return false;
  }
  return false;
}

StreamReader::StreamReader(ReadLimits limits, StartMode mode)
    : impl_(std::make_unique<Impl>(limits, mode)) {}
StreamReader::~StreamReader() = default;
StreamReader::StreamReader(StreamReader&&) noexcept = default;
StreamReader& StreamReader::operator=(StreamReader&&) noexcept = default;

void StreamReader::push(std::span<const std::uint8_t> bytes) {
  if (impl_->closed || impl_->state == Impl::State::kDead) return;
  impl_->buffer.insert(impl_->buffer.end(), bytes.begin(), bytes.end());
}

void StreamReader::close() { impl_->closed = true; }

std::optional<DecodedUnit> StreamReader::next() {
  std::optional<DecodedUnit> out;
  while (!out && impl_->step(out)) {
  }
  return out;
}

void StreamReader::recycle(Image texture) { impl_->pool.give(std::move(texture)); }
void StreamReader::recycle(DeltaMap delta) { impl_->pool.give(std::move(delta)); }

void StreamReader::keep_pictures(bool keep) {
  impl_->keep_pictures = impl_->stream.keep_pictures = keep;
  if (impl_->stream.video) impl_->stream.video->keep_pictures = keep;
}

bool StreamReader::done() const { return impl_->state == Impl::State::kDead; }
const std::optional<StreamHeader>& StreamReader::header() const { return impl_->stream.header; }
const std::vector<StreamError>& StreamReader::errors() const { return impl_->errors; }

}  // namespace stereocast
