// The incremental reader: buffers input, finds segments (spec §2) and resynchronises on the
// SYNC pattern after damage (spec §3.3).
#include <algorithm>

#include "chunk.h"
#include "segment_parser.h"
#include "stereocast/bitstream.h"

namespace stereocast {

using namespace bitstream_internal;

struct StreamReader::Impl {
  ReadLimits limits;
  StartMode mode;
  enum class State { kSignature, kSegment, kScan, kDead } state;
  std::vector<std::uint8_t> buffer;
  std::size_t pos = 0;     // into buffer
  std::uint64_t base = 0;  // stream offset of buffer[0]
  bool closed = false;
  std::optional<StreamHeader> header;
  std::vector<StreamError> errors;

  Impl(ReadLimits l, StartMode m)
      : limits(l),
        mode(m),
        state(m == StartMode::kStreamStart ? State::kSignature : State::kScan) {}

  std::size_t available() const { return buffer.size() - pos; }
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
  bool at_sync() const {
    const auto& sync = sync_chunk_bytes();
    return available() >= sync.size() &&
           std::equal(sync.begin(), sync.end(), buffer.begin() + static_cast<std::ptrdiff_t>(pos));
  }

  // Each step either produces a unit, consumes bytes, or returns false (needs more input).
  bool step(std::optional<DecodedUnit>& out);
  bool step_signature();
  bool step_scan();
  bool step_segment(std::optional<DecodedUnit>& out);
};

bool StreamReader::Impl::step_signature() {
  if (available() < kSignatureSize) {
    if (!closed) return false;
    report(StreamErrorId::kBadSignature, base + pos, "stream shorter than its signature");
    state = State::kDead;
    return true;
  }
  if (!std::equal(kSignature.begin(), kSignature.end(),
                  buffer.begin() + static_cast<std::ptrdiff_t>(pos))) {
    report(StreamErrorId::kBadSignature, base + pos, "not a stereocast stream (no signature)");
    state = State::kScan;
    return true;
  }
  pos += kSignatureSize;
  state = State::kSegment;
  return true;
}

bool StreamReader::Impl::step_scan() {
  const auto& sync = sync_chunk_bytes();
  const auto begin = buffer.begin() + static_cast<std::ptrdiff_t>(pos);
  const auto found = std::search(begin, buffer.end(), sync.begin(), sync.end());
  if (found != buffer.end()) {
    pos = static_cast<std::size_t>(found - buffer.begin());
    state = State::kSegment;
    return true;
  }
  // Keep the last sync.size() - 1 bytes: they may start a SYNC that is still arriving.
  const std::size_t keep = sync.size() - 1;
  if (available() > keep) pos = buffer.size() - keep;
  if (closed) {
    pos = buffer.size();
    state = State::kDead;
    return true;
  }
  return false;
}

bool StreamReader::Impl::step_segment(std::optional<DecodedUnit>& out) {
  if (available() == 0) {
    if (closed) state = State::kDead;
    return closed;
  }
  if (!at_sync()) {
    const auto& sync = sync_chunk_bytes();
    const std::size_t n = std::min(available(), sync.size());
    const bool prefix =
        std::equal(buffer.begin() + static_cast<std::ptrdiff_t>(pos),
                   buffer.begin() + static_cast<std::ptrdiff_t>(pos + n), sync.begin());
    if (prefix && !closed) return false;  // a SYNC still arriving
    report(prefix ? StreamErrorId::kTruncated : StreamErrorId::kMissingSync, base + pos,
           prefix ? "stream ends inside a SYNC chunk" : "no SYNC chunk where a segment must begin");
    state = State::kScan;
    if (prefix) pos = buffer.size();
    return true;
  }
  const std::span<const std::uint8_t> bytes(buffer.data() + pos, available());
  SegmentOutcome o = parse_segment(bytes, closed, header, limits, mode == StartMode::kMidStream);
  switch (o.kind) {
    case SegmentOutcome::kNeedMore:
      return false;
    case SegmentOutcome::kUnit:
      o.unit->info.offset = base + pos;
      for (ChunkInfo& c : o.unit->info.chunks) c.offset += base + pos;
      out = std::move(o.unit);
      pos += o.consumed;
      return true;
    case SegmentOutcome::kFatal:
      report(o.error.id, base + pos + o.error.offset, o.error.message);
      state = State::kDead;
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
      return step_scan();
    case State::kSegment:
      return step_segment(out);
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

bool StreamReader::done() const { return impl_->state == Impl::State::kDead; }
const std::optional<StreamHeader>& StreamReader::header() const { return impl_->header; }
const std::vector<StreamError>& StreamReader::errors() const { return impl_->errors; }

}  // namespace stereocast
