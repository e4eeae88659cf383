#include "stream_surgery.h"

#include <zlib.h>

#include <cassert>
#include <cstring>

namespace stereocast::conformance {
namespace {

std::uint32_t get_u32(std::span<const std::uint8_t> b, std::size_t at) {
  return std::uint32_t(b[at]) << 24 | std::uint32_t(b[at + 1]) << 16 |
         std::uint32_t(b[at + 2]) << 8 | b[at + 3];
}

}  // namespace

void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = std::uint8_t(v >> (24 - 8 * i));
}
void put_u64(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + i] = std::uint8_t(v >> (56 - 8 * i));
}

EditableStream EditableStream::split(std::span<const std::uint8_t> bytes) {
  EditableStream s;
  s.signature.assign(bytes.begin(), bytes.begin() + 8);
  std::size_t pos = 8;
  while (pos < bytes.size()) {
    assert(bytes.size() - pos >= 12);
    const std::uint32_t length = get_u32(bytes, pos);
    EditableChunk c;
    std::memcpy(c.type.data(), bytes.data() + pos + 4, 4);
    c.payload.assign(bytes.begin() + static_cast<std::ptrdiff_t>(pos + 8),
                     bytes.begin() + static_cast<std::ptrdiff_t>(pos + 8 + length));
    s.chunks.push_back(std::move(c));
    pos += 12 + length;
  }
  return s;
}

void EditableStream::fix_unit_sizes() {
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    if (std::memcmp(chunks[i].type.data(), "AUHD", 4) != 0) continue;
    std::uint64_t body = 0;
    for (std::size_t j = i + 1; j < chunks.size() && std::memcmp(chunks[j].type.data(), "SYNC", 4);
         ++j)
      body += 12 + chunks[j].payload.size();
    put_u64(chunks[i].payload, 20, body);
  }
}

std::vector<std::uint8_t> EditableStream::join() const {
  std::vector<std::uint8_t> out = signature;
  for (const EditableChunk& c : chunks) {
    const std::size_t at = out.size();
    out.resize(at + 8);
    put_u32(out, at, static_cast<std::uint32_t>(c.payload.size()));
    std::memcpy(out.data() + at + 4, c.type.data(), 4);
    out.insert(out.end(), c.payload.begin(), c.payload.end());
    uLong crc = crc32(0L, Z_NULL, 0);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(c.type.data()), 4);
    crc = crc32(crc, c.payload.data(), static_cast<uInt>(c.payload.size()));
    const std::size_t end = out.size();
    out.resize(end + 4);
    put_u32(out, end, c.keep_crc ? c.crc : static_cast<std::uint32_t>(crc));
  }
  return out;
}

int EditableStream::find(const char* type, int n) const {
  for (std::size_t i = 0; i < chunks.size(); ++i)
    if (std::memcmp(chunks[i].type.data(), type, 4) == 0 && n-- == 0) return static_cast<int>(i);
  return -1;
}

std::size_t EditableStream::offset_of(int i) const {
  std::size_t at = signature.size();
  for (int k = 0; k < i; ++k) at += 12 + chunks[static_cast<std::size_t>(k)].payload.size();
  return at;
}

}  // namespace stereocast::conformance
