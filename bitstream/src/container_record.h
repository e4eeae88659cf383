// The pieces of spec/containers.md that do not depend on a container library: the unit record
// (a unit's bytes without its base picture), the NAL framing that lets a demuxer rebuild the
// base picture's Annex B bytes exactly from any container's form of them, and the SEI message
// that carries a record inside an HEVC access unit (Matroska, MP4).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "stereocast/status.h"

namespace stereocast::bitstream_internal {

// "SCST", then the record version: identifies a record in a data stream or an SEI (§2).
inline constexpr std::array<std::uint8_t, 4> kRecordMagic{'S', 'C', 'S', 'T'};
inline constexpr std::uint8_t kRecordVersion = 1;
// The user_data_unregistered UUID of the stereocast SEI (§4): random, fixed forever.
inline constexpr std::array<std::uint8_t, 16> kSeiUuid{
    0x5c, 0x3a, 0x57, 0x0e, 0x8b, 0x21, 0x4f, 0x6d, 0x9a, 0x44, 0x13, 0xc7, 0xe2, 0x58, 0xb6, 0x0f};

// How the base picture's Annex B bytes are framed: the zero bytes before each NAL unit's
// 0x01 (at least 2: the start code's own) and after the last one. A NAL unit never ends in
// 0x00 (H.265 §7.4.2), so the split of an Annex B buffer into these and the NAL units is
// unique, and a demuxer rebuilds the bytes from the NAL units alone (§3).
struct NalFraming {
  std::vector<std::uint8_t> zeros_before;  // one per NAL unit
  std::uint8_t zeros_after = 0;
};

// The NAL units of an Annex B buffer (without start codes or the zeros around them), and its
// framing. Nothing when it does not start with a start code or a count exceeds 255.
struct AnnexB {
  std::vector<std::span<const std::uint8_t>> nals;
  NalFraming framing;
};
std::optional<AnnexB> split_annex_b(std::span<const std::uint8_t> data);
// The NAL units of a buffer of length-prefixed NAL units (`length_size` bytes, big-endian),
// as Matroska and MP4 store HEVC; nothing when a length runs past the end.
std::optional<std::vector<std::span<const std::uint8_t>>> split_length_prefixed(
    std::span<const std::uint8_t> data, int length_size);
// The Annex B bytes of `nals` with `framing` (as many NAL units as framing entries).
std::vector<std::uint8_t> join_annex_b(std::span<const std::span<const std::uint8_t>> nals,
                                       const NalFraming& framing);

// One unit's record (§2). `bytes` are the elementary stream's bytes from the end of the
// previous unit (so the first record holds the signature) to the end of this unit, less the
// base picture's `elided_length` bytes at `elided_offset` when `elided` is set.
struct UnitRecord {
  bool elided = false;
  bool random_access = false;
  std::uint64_t index = 0;    // the unit's AUHD index (informative)
  std::uint64_t sent_us = 0;  // sender's wall clock at output, µs since 1970 UTC; 0 unknown
  std::uint32_t elided_offset = 0, elided_length = 0;
  NalFraming framing;
  std::vector<std::uint8_t> bytes;
};
std::vector<std::uint8_t> write_unit_record(const UnitRecord& record);
// The largest base picture a record may elide (spec/containers.md §2): 64 MiB, 15 Gbit/s at
// 30 pictures a second.
inline constexpr std::uint32_t kMaxElidedBytes = 64u << 20;
// kCorruptStream for anything that is not a complete record of version 1; with `prefix` (the
// transport ended inside it) its bytes may end before the base picture's place.
Result<UnitRecord> read_unit_record(std::span<const std::uint8_t> data, bool prefix);
bool starts_like_record(std::span<const std::uint8_t> data);

// The elementary bytes of a record with its base picture put back: `picture` must be
// `elided_length` bytes, else the gap is filled with zeros, so that the stream's offsets stay
// and its reader reports the unit's TXTR as damaged (its stored CRC no longer matches). A
// prefix record's bytes come out as they are (its reader reports the unit truncated).
std::vector<std::uint8_t> restore_unit(const UnitRecord& record,
                                       std::optional<std::span<const std::uint8_t>> picture);

// A suffix SEI NAL unit (type 40, no start code) with one user_data_unregistered message:
// the UUID and `payload`, emulation prevention applied.
std::vector<std::uint8_t> stereocast_sei_nal(std::span<const std::uint8_t> payload);
// The payload of a stereocast SEI NAL unit (emulation prevention removed); nothing for any
// other NAL unit.
std::optional<std::vector<std::uint8_t>> stereocast_sei_payload(std::span<const std::uint8_t> nal);

}  // namespace stereocast::bitstream_internal
