#include "chunk.h"

#include <zlib.h>

#include "byte_io.h"

namespace stereocast::bitstream_internal {

std::string type_name(const ChunkType& t) {
  std::string s;
  for (char c : t) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7F) {
      s += c;
    } else {
      static const char* kHex = "0123456789abcdef";
      s += "\\x";
      s += kHex[u >> 4];
      s += kHex[u & 15];
    }
  }
  return s;
}

std::uint32_t crc32_of(std::span<const std::uint8_t> bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes uInt lengths: feed huge buffers in pieces.
  while (!bytes.empty()) {
    const std::size_t n = std::min<std::size_t>(bytes.size(), 1u << 30);
    crc = crc32(crc, bytes.data(), static_cast<uInt>(n));
    bytes = bytes.subspan(n);
  }
  return static_cast<std::uint32_t>(crc);
}

std::uint32_t chunk_crc(const ChunkType& type, std::span<const std::uint8_t> payload) {
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, reinterpret_cast<const Bytef*>(type.data()), 4);
  while (!payload.empty()) {
    const std::size_t n = std::min<std::size_t>(payload.size(), 1u << 30);
    crc = crc32(crc, payload.data(), static_cast<uInt>(n));
    payload = payload.subspan(n);
  }
  return static_cast<std::uint32_t>(crc);
}

void write_chunk(std::vector<std::uint8_t>& out, const ChunkType& type,
                 std::span<const std::uint8_t> payload) {
  ByteWriter w(out);
  w.u32(static_cast<std::uint32_t>(payload.size()));
  for (char c : type) w.u8(static_cast<std::uint8_t>(c));
  w.bytes(payload);
  w.u32(chunk_crc(type, payload));
}

const std::array<std::uint8_t, kSyncChunkSize>& sync_chunk_bytes() {
  static const std::array<std::uint8_t, kSyncChunkSize> bytes = [] {
    std::vector<std::uint8_t> v;
    write_chunk(v, chunk_type::kSync, kSyncPayload);
    std::array<std::uint8_t, kSyncChunkSize> a{};
    std::copy(v.begin(), v.end(), a.begin());
    return a;
  }();
  return bytes;
}

}  // namespace stereocast::bitstream_internal
