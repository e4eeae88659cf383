// The chunk layer (spec §3): length, type, payload, CRC-32; the signature and SYNC marker.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace stereocast::bitstream_internal {

using ChunkType = std::array<char, 4>;

namespace chunk_type {
inline constexpr ChunkType kSync{'S', 'Y', 'N', 'C'};
inline constexpr ChunkType kStreamHeader{'S', 'H', 'D', 'R'};
inline constexpr ChunkType kUnitHeader{'A', 'U', 'H', 'D'};
inline constexpr ChunkType kPlacement{'P', 'L', 'A', 'C'};
inline constexpr ChunkType kView{'V', 'I', 'E', 'W'};
inline constexpr ChunkType kTexture{'T', 'X', 'T', 'R'};
inline constexpr ChunkType kDelta{'D', 'L', 'T', 'A'};
inline constexpr ChunkType kCorrespondences{'c', 'o', 'r', 'r'};
inline constexpr ChunkType kViewingZone{'z', 'o', 'n', 'e'};
inline constexpr ChunkType kOcclusionLayer{'o', 'c', 'c', 'l'};
}  // namespace chunk_type

// length (4) + type (4) before the payload, CRC (4) after it.
inline constexpr std::size_t kChunkOverhead = 12;
inline constexpr std::size_t kSignatureSize = 8;
inline constexpr std::array<std::uint8_t, kSignatureSize> kSignature{0x8A, 'S', 'C',  'A',
                                                                     'S',  'T', 0x0D, 0x0A};
inline constexpr std::array<std::uint8_t, 8> kSyncPayload{0x9D, 0x2B, 0x57, 0xC1,
                                                          0x00, 0xFF, 0x6E, 0x38};
inline constexpr std::size_t kSyncChunkSize = kChunkOverhead + kSyncPayload.size();

// Bit 5 of the first type byte clear (an upper-case letter): a decoder that does not know
// the chunk must not decode the unit that holds it. Set (lower case): it may skip it.
inline bool is_critical(const ChunkType& t) { return (static_cast<unsigned>(t[0]) & 0x20u) == 0; }
std::string type_name(const ChunkType& t);

// CRC-32 (ISO-HDLC, as zlib and PNG) of the type bytes followed by the payload.
std::uint32_t chunk_crc(const ChunkType& type, std::span<const std::uint8_t> payload);
std::uint32_t crc32_of(std::span<const std::uint8_t> bytes);

void write_chunk(std::vector<std::uint8_t>& out, const ChunkType& type,
                 std::span<const std::uint8_t> payload);
// The complete 20-byte SYNC chunk, the pattern a reader searches for to resynchronise.
const std::array<std::uint8_t, kSyncChunkSize>& sync_chunk_bytes();

// A chunk whose bytes all lie inside the span it was read from.
struct RawChunk {
  std::size_t offset = 0;  // of the length field, relative to that span
  ChunkType type{};
  std::span<const std::uint8_t> payload;
  std::uint32_t stored_crc = 0;
  std::size_t end() const { return offset + kChunkOverhead + payload.size(); }
  bool crc_ok() const {
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
    return true;  // fuzz builds only: let mutated payloads reach the parsers behind the CRC
#else
    return chunk_crc(type, payload) == stored_crc;
#endif
  }
};

}  // namespace stereocast::bitstream_internal
