#include "stream_surgery.h"

#include <zlib.h>

#include <algorithm>
#include <cassert>
#include <cstring>

#include "conformance_scene.h"
#include "stereocast/bitstream.h"

namespace stereocast::conformance {
namespace {

std::uint32_t get_u32(std::span<const std::uint8_t> b, std::size_t at) {
  return std::uint32_t(b[at]) << 24 | std::uint32_t(b[at + 1]) << 16 |
         std::uint32_t(b[at + 2]) << 8 | b[at + 3];
}

// The frame header: single segment (no window descriptor), 8-byte content size.
std::vector<std::uint8_t> zstd_frame_header(std::uint64_t size) {
  std::vector<std::uint8_t> f = {0x28, 0xB5, 0x2F, 0xFD, 0xE0};
  for (int i = 0; i < 8; ++i) f.push_back(std::uint8_t(size >> (8 * i)));
  return f;
}

// A block header: last-block bit, type (0 raw, 1 RLE), size, 3 bytes little-endian.
void zstd_block_header(std::vector<std::uint8_t>& f, bool last, unsigned type, std::uint32_t n) {
  const std::uint32_t h = (last ? 1u : 0u) | type << 1 | n << 3;
  for (int i = 0; i < 3; ++i) f.push_back(std::uint8_t(h >> (8 * i)));
}

constexpr std::uint64_t kMaxBlock = 128 * 1024;  // Block_Maximum_Size

}  // namespace

std::vector<std::uint8_t> zstd_raw_frame(std::span<const std::uint8_t> content) {
  std::vector<std::uint8_t> f = zstd_frame_header(content.size());
  std::size_t at = 0;
  do {
    const std::size_t n = std::min<std::size_t>(kMaxBlock, content.size() - at);
    zstd_block_header(f, at + n == content.size(), 0, static_cast<std::uint32_t>(n));
    f.insert(f.end(), content.begin() + static_cast<std::ptrdiff_t>(at),
             content.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
  } while (at < content.size());
  return f;
}

std::vector<std::uint8_t> zstd_rle_frame(std::uint64_t size, std::uint8_t byte) {
  std::vector<std::uint8_t> f = zstd_frame_header(size);
  for (std::uint64_t at = 0; at < size;) {
    const std::uint64_t n = std::min(kMaxBlock, size - at);
    at += n;
    zstd_block_header(f, at == size, 1, static_cast<std::uint32_t>(n));
    f.push_back(byte);
  }
  return f;
}

std::vector<std::uint8_t> uniform_stream(std::uint32_t width, std::uint32_t height, int views,
                                         std::span<const std::uint8_t> delta_content) {
  StreamOptions o;
  o.texture_predictor = o.delta_predictor = Predictor::kNone;
  o.texture_subtract_green = false;
  StreamWriter w(o);
  AccessUnit unit = make_unit(16, 8, views, 0, 0);
  for (ReferenceView& v : unit.views) v.correspondences.clear();
  [[maybe_unused]] const Status added = w.add(unit);
  assert(added.ok());
  EditableStream s = EditableStream::split(w.finish());
  auto& shdr = s.chunks[static_cast<std::size_t>(s.find("SHDR"))].payload;
  put_u32(shdr, 12, width);
  put_u32(shdr, 16, height);
  const std::uint64_t n = std::uint64_t{width} * height;
  for (int v = 0; v < views; ++v) {
    auto& view = s.chunks[static_cast<std::size_t>(s.find("VIEW", v))].payload;
    put_u32(view, 2, width);
    put_u32(view, 6, height);
    auto& txtr = s.chunks[static_cast<std::size_t>(s.find("TXTR", v))].payload;
    txtr.resize(4);  // lossless, no predictor, no colour transform
    const auto texture = zstd_rle_frame(3 * n, 0);
    txtr.insert(txtr.end(), texture.begin(), texture.end());
    auto& dlta = s.chunks[static_cast<std::size_t>(s.find("DLTA", v))].payload;
    dlta.resize(20);
    put_u64(dlta, 4, 0x3FF0000000000000u);  // offset 1: every code 0 is δ = 1
    const auto delta = delta_content.empty() ? zstd_rle_frame((n + 7) / 8 + 2 * n, 0)
                                             : zstd_raw_frame(delta_content);
    dlta.insert(dlta.end(), delta.begin(), delta.end());
  }
  s.fix_unit_sizes();
  return s.join();
}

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
