#include "elementary_units.h"

#include <algorithm>
#include <string>

#include "byte_io.h"
#include "chunk.h"

namespace stereocast::bitstream_internal {
namespace {

Status corrupt(std::uint64_t offset, const std::string& why) {
  return Status(ErrorCode::kCorruptStream, "the stream cannot be muxed: " + why + " at byte " +
                                               std::to_string(offset) +
                                               " (mux a valid stream: stereocast-inspect --check)");
}

}  // namespace

void ElementarySplitter::push(std::span<const std::uint8_t> bytes) {
  pending_.insert(pending_.end(), bytes.begin(), bytes.end());
}

Result<std::optional<ElementaryUnit>> ElementarySplitter::next() {
  const std::span<const std::uint8_t> d(pending_);
  std::size_t pos = 0;
  if (d.size() >= kSignatureSize && std::equal(kSignature.begin(), kSignature.end(), d.begin())) {
    if (signature_seen_)
      return Status(ErrorCode::kUnsupportedInput,
                    "a second stream starts at byte " + std::to_string(consumed_) +
                        ": a container carries one stream (mux each separately)");
    pos = kSignatureSize;
  } else if (!signature_seen_ && consumed_ == 0) {
    if (d.size() < kSignatureSize) return std::optional<ElementaryUnit>();
    return corrupt(0, "no signature");
  }
  const auto& sync = sync_chunk_bytes();
  if (d.size() < pos + sync.size()) return std::optional<ElementaryUnit>();
  if (!std::equal(sync.begin(), sync.end(), d.begin() + std::ptrdiff_t(pos)))
    return corrupt(consumed_ + pos, "no SYNC");
  pos += sync.size();
  ElementaryUnit unit;
  std::optional<std::size_t> body_end;
  bool view_seen = false, picture_seen = false;
  // Chunks up to the AUHD, then the body's, until the body ends.
  while (!body_end || pos < *body_end) {
    if (d.size() < pos + 8) return std::optional<ElementaryUnit>();
    ByteReader header(d.subspan(pos, 8));
    const std::uint32_t length = header.u32();
    const ChunkType type{char(d[pos + 4]), char(d[pos + 5]), char(d[pos + 6]), char(d[pos + 7])};
    if (length > (std::uint64_t{1} << 30)) return corrupt(consumed_ + pos, "a chunk beyond 1 GiB");
    const std::size_t end = pos + kChunkOverhead + length;
    if (body_end && end > *body_end) return corrupt(consumed_ + pos, "a chunk past its unit");
    if (d.size() < end) return std::optional<ElementaryUnit>();
    const std::span<const std::uint8_t> payload = d.subspan(pos + 8, length);
    if (chunk_crc(type, payload) != ByteReader(d.subspan(end - 4, 4)).u32())
      return corrupt(consumed_ + pos, "a chunk CRC mismatch");
    ByteReader r(payload);
    if (type == chunk_type::kStreamHeader) {
      r.u8();
      r.u8();
      profile_ = r.u8();
      r.u8();
      time_base_.numerator = r.u32();
      time_base_.denominator = r.u32();
      if (r.failed() || time_base_.numerator == 0 || time_base_.denominator == 0)
        return corrupt(consumed_ + pos, "a bad stream header");
    } else if (type == chunk_type::kUnitHeader && !body_end) {
      unit.index = r.u64();
      unit.timestamp = r.i64();
      r.u16();
      unit.random_access = (r.u8() & 2) != 0;
      r.u8();
      const std::uint64_t body = r.u64();
      if (r.failed() || body > (std::uint64_t{4} << 30) || !profile_)
        return corrupt(consumed_ + pos, "a bad unit header (or no stream header before it)");
      body_end = end + body;
    } else if (type == chunk_type::kView && body_end && !view_seen) {
      r.u16();
      unit.width = static_cast<int>(r.u32());
      unit.height = static_cast<int>(r.u32());
      view_seen = true;
    } else if (type == chunk_type::kTexture && body_end && !picture_seen && length >= 4) {
      unit.picture_offset = pos + 8 + 4;  // after the coding, predictor, transform, reserved
      unit.picture_length = length - 4;
      picture_seen = true;
    }
    pos = end;
  }
  if (!picture_seen) return corrupt(consumed_, "a unit without a texture");
  signature_seen_ = true;
  unit.bytes.assign(pending_.begin(), pending_.begin() + std::ptrdiff_t(pos));
  pending_.erase(pending_.begin(), pending_.begin() + std::ptrdiff_t(pos));
  consumed_ += pos;
  return std::optional<ElementaryUnit>(std::move(unit));
}

Status ElementarySplitter::finish() const {
  if (pending_.empty()) return Status::Ok();
  return corrupt(consumed_, "the stream ends inside a unit");
}

}  // namespace stereocast::bitstream_internal
