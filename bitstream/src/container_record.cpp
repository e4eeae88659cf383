// spec/containers.md §2–4: unit records, NAL framing and the stereocast SEI.
#include "container_record.h"

#include <algorithm>
#include <cstring>

#include "byte_io.h"

namespace stereocast::bitstream_internal {
namespace {

constexpr std::uint8_t kFlagElided = 1, kFlagRandomAccess = 2;
constexpr int kSuffixSeiType = 40, kUserDataUnregistered = 5;

}  // namespace

std::optional<AnnexB> split_annex_b(std::span<const std::uint8_t> d) {
  AnnexB out;
  std::size_t i = 0;
  while (true) {
    // Zeros, then 0x01 (a NAL unit follows) or the end (the trailing zeros).
    std::size_t zeros = 0;
    while (i < d.size() && d[i] == 0) ++i, ++zeros;
    if (i == d.size()) {
      if (out.nals.empty() || zeros > 255) return std::nullopt;
      out.framing.zeros_after = static_cast<std::uint8_t>(zeros);
      return out;
    }
    if (d[i] != 1 || zeros < 2 || zeros > 255) return std::nullopt;
    ++i;
    // The NAL unit runs to the next 00 00 00 or 00 00 01 (or the end), less its trailing zeros
    // (there are none in a conforming NAL unit; they belong to the framing).
    const std::size_t begin = i;
    while (i < d.size() && !(i + 2 < d.size() && d[i] == 0 && d[i + 1] == 0 && d[i + 2] <= 1)) ++i;
    std::size_t end = i;
    while (end > begin && d[end - 1] == 0) --end;
    if (end == begin) return std::nullopt;
    out.nals.push_back(d.subspan(begin, end - begin));
    out.framing.zeros_before.push_back(static_cast<std::uint8_t>(zeros));
    i = end;
  }
}

std::optional<std::vector<std::span<const std::uint8_t>>> split_length_prefixed(
    std::span<const std::uint8_t> d, int length_size) {
  std::vector<std::span<const std::uint8_t>> nals;
  std::size_t i = 0;
  while (i < d.size()) {
    if (d.size() - i < std::size_t(length_size)) return std::nullopt;
    std::size_t n = 0;
    for (int k = 0; k < length_size; ++k) n = (n << 8) | d[i + std::size_t(k)];
    i += std::size_t(length_size);
    if (n > d.size() - i) return std::nullopt;
    if (n > 0) nals.push_back(d.subspan(i, n));
    i += n;
  }
  return nals;
}

std::vector<std::uint8_t> join_annex_b(std::span<const std::span<const std::uint8_t>> nals,
                                       const NalFraming& framing) {
  std::vector<std::uint8_t> out;
  for (std::size_t k = 0; k < nals.size(); ++k) {
    out.insert(out.end(), framing.zeros_before[k], 0);
    out.push_back(1);
    out.insert(out.end(), nals[k].begin(), nals[k].end());
  }
  out.insert(out.end(), framing.zeros_after, 0);
  return out;
}

bool starts_like_record(std::span<const std::uint8_t> d) {
  return d.size() >= 5 && std::equal(kRecordMagic.begin(), kRecordMagic.end(), d.begin()) &&
         d[4] == kRecordVersion;
}

std::vector<std::uint8_t> write_unit_record(const UnitRecord& r) {
  std::vector<std::uint8_t> out(kRecordMagic.begin(), kRecordMagic.end());
  out.reserve(64 + r.framing.zeros_before.size() + r.bytes.size());
  ByteWriter w(out);
  w.u8(kRecordVersion);
  w.u8(static_cast<std::uint8_t>((r.elided ? kFlagElided : 0) |
                                 (r.random_access ? kFlagRandomAccess : 0)));
  w.u16(0);
  w.u64(r.index);
  w.u64(r.sent_us);
  if (r.elided) {
    w.u32(r.elided_offset);
    w.u32(r.elided_length);
    w.u16(static_cast<std::uint16_t>(r.framing.zeros_before.size()));
    w.bytes(r.framing.zeros_before);
    w.u8(r.framing.zeros_after);
  }
  w.bytes(r.bytes);
  return out;
}

Result<UnitRecord> read_unit_record(std::span<const std::uint8_t> data, bool prefix) {
  const auto bad = [](const char* why) {
    return Status(ErrorCode::kCorruptStream, std::string("not a stereocast unit record: ") + why);
  };
  if (!starts_like_record(data)) return bad("no SCST magic of version 1");
  ByteReader r(data.subspan(5));
  UnitRecord out;
  const std::uint8_t flags = r.u8();
  const std::uint16_t reserved = r.u16();
  out.elided = flags & kFlagElided;
  out.random_access = flags & kFlagRandomAccess;
  out.index = r.u64();
  out.sent_us = r.u64();
  if (out.elided) {
    out.elided_offset = r.u32();
    out.elided_length = r.u32();
    const std::span<const std::uint8_t> zeros = r.bytes(r.u16());
    out.framing.zeros_before.assign(zeros.begin(), zeros.end());
    out.framing.zeros_after = r.u8();
  }
  const std::span<const std::uint8_t> rest = r.rest();
  if (r.failed()) return bad("cut short");
  if ((flags & ~(kFlagElided | kFlagRandomAccess)) != 0 || reserved != 0)
    return bad("reserved bits set");
  if (out.elided &&
      ((!prefix && out.elided_offset > rest.size()) || out.framing.zeros_before.empty() ||
       std::any_of(out.framing.zeros_before.begin(), out.framing.zeros_before.end(),
                   [](auto z) { return z < 2; })))
    return bad("a base picture elided outside the record or with no NAL unit");
  // The demuxer allocates the picture's place before it has the picture (restore_unit): a
  // record may not make it allocate more than any broadcast picture needs.
  if (out.elided && out.elided_length > kMaxElidedBytes)
    return bad("a base picture elided beyond 64 MiB");
  out.bytes.assign(rest.begin(), rest.end());
  return out;
}

std::vector<std::uint8_t> restore_unit(const UnitRecord& r,
                                       std::optional<std::span<const std::uint8_t>> picture) {
  if (!r.elided || r.elided_offset > r.bytes.size()) return r.bytes;
  std::vector<std::uint8_t> out;
  out.reserve(r.bytes.size() + r.elided_length);
  out.insert(out.end(), r.bytes.begin(), r.bytes.begin() + std::ptrdiff_t(r.elided_offset));
  if (picture && picture->size() == r.elided_length)
    out.insert(out.end(), picture->begin(), picture->end());
  else
    out.insert(out.end(), r.elided_length, 0);
  out.insert(out.end(), r.bytes.begin() + std::ptrdiff_t(r.elided_offset), r.bytes.end());
  return out;
}

std::vector<std::uint8_t> stereocast_sei_nal(std::span<const std::uint8_t> payload) {
  // sei_rbsp: payload type, payload size (0xFF per 255), the message, rbsp_trailing_bits.
  std::vector<std::uint8_t> rbsp;
  rbsp.push_back(kUserDataUnregistered);
  std::size_t size = kSeiUuid.size() + payload.size();
  for (; size >= 255; size -= 255) rbsp.push_back(0xFF);
  rbsp.push_back(static_cast<std::uint8_t>(size));
  rbsp.insert(rbsp.end(), kSeiUuid.begin(), kSeiUuid.end());
  rbsp.insert(rbsp.end(), payload.begin(), payload.end());
  rbsp.push_back(0x80);
  // NAL unit header (type 40, layer 0, temporal id plus 1 = 1), then emulation prevention:
  // no 00 00 followed by 00..03 inside a NAL unit.
  std::vector<std::uint8_t> nal{static_cast<std::uint8_t>(kSuffixSeiType << 1), 1};
  int zeros = 0;
  for (const std::uint8_t b : rbsp) {
    if (zeros >= 2 && b <= 3) {
      nal.push_back(3);
      zeros = 0;
    }
    nal.push_back(b);
    zeros = b == 0 ? zeros + 1 : 0;
  }
  return nal;
}

std::optional<std::vector<std::uint8_t>> stereocast_sei_payload(std::span<const std::uint8_t> nal) {
  if (nal.size() < 2 + 2 + kSeiUuid.size() || ((nal[0] >> 1) & 0x3F) != kSuffixSeiType)
    return std::nullopt;
  std::vector<std::uint8_t> rbsp;
  rbsp.reserve(nal.size());
  int zeros = 0;
  for (std::size_t i = 2; i < nal.size(); ++i) {
    if (zeros >= 2 && nal[i] == 3) {
      zeros = 0;
      continue;
    }
    rbsp.push_back(nal[i]);
    zeros = nal[i] == 0 ? zeros + 1 : 0;
  }
  std::size_t i = 0;
  if (rbsp[i++] != kUserDataUnregistered) return std::nullopt;
  std::size_t size = 0;
  while (i < rbsp.size() && rbsp[i] == 0xFF) size += 255, ++i;
  if (i == rbsp.size()) return std::nullopt;
  size += rbsp[i++];
  if (size < kSeiUuid.size() || size > rbsp.size() - i ||
      !std::equal(kSeiUuid.begin(), kSeiUuid.end(), rbsp.begin() + std::ptrdiff_t(i)))
    return std::nullopt;
  return std::vector<std::uint8_t>(rbsp.begin() + std::ptrdiff_t(i + kSeiUuid.size()),
                                   rbsp.begin() + std::ptrdiff_t(i + size));
}

}  // namespace stereocast::bitstream_internal
