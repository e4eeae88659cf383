// MD5 after RFC 1321, for the conformance manifest's plane checksums (not for security).
#include <array>
#include <cmath>

#include "stereocast/plane_digest.h"

namespace stereocast {
namespace {

constexpr std::array<std::uint32_t, 64> kShift{
    7,  12, 17, 22, 7,  12, 17, 22, 7,  12, 17, 22, 7,  12, 17, 22, 5,  9,  14, 20, 5,  9,
    14, 20, 5,  9,  14, 20, 5,  9,  14, 20, 4,  11, 16, 23, 4,  11, 16, 23, 4,  11, 16, 23,
    4,  11, 16, 23, 6,  10, 15, 21, 6,  10, 15, 21, 6,  10, 15, 21, 6,  10, 15, 21};

std::array<std::uint32_t, 64> sine_table() {
  std::array<std::uint32_t, 64> k{};
  for (int i = 0; i < 64; ++i)
    k[i] = static_cast<std::uint32_t>(std::floor(std::fabs(std::sin(i + 1.0)) * 4294967296.0));
  return k;
}

std::uint32_t rotl(std::uint32_t x, std::uint32_t c) { return (x << c) | (x >> (32 - c)); }

void md5_block(std::array<std::uint32_t, 4>& h, const std::uint8_t* block) {
  static const std::array<std::uint32_t, 64> K = sine_table();
  std::uint32_t m[16];
  for (int i = 0; i < 16; ++i)
    m[i] = std::uint32_t(block[4 * i]) | std::uint32_t(block[4 * i + 1]) << 8 |
           std::uint32_t(block[4 * i + 2]) << 16 | std::uint32_t(block[4 * i + 3]) << 24;
  std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3];
  for (std::uint32_t i = 0; i < 64; ++i) {
    std::uint32_t f, g;
    if (i < 16) {
      f = (b & c) | (~b & d);
      g = i;
    } else if (i < 32) {
      f = (d & b) | (~d & c);
      g = (5 * i + 1) % 16;
    } else if (i < 48) {
      f = b ^ c ^ d;
      g = (3 * i + 5) % 16;
    } else {
      f = c ^ (b | ~d);
      g = (7 * i) % 16;
    }
    const std::uint32_t next = b + rotl(a + f + K[i] + m[g], kShift[i]);
    a = d;
    d = c;
    c = b;
    b = next;
  }
  h[0] += a;
  h[1] += b;
  h[2] += c;
  h[3] += d;
}

}  // namespace

std::string md5_hex(std::span<const std::uint8_t> bytes) {
  std::array<std::uint32_t, 4> h{0x67452301, 0xefcdab89, 0x98badcfe, 0x10325476};
  std::size_t full = bytes.size() / 64;
  for (std::size_t i = 0; i < full; ++i) md5_block(h, bytes.data() + 64 * i);
  // The tail, 0x80, zeros, then the bit length (little-endian): one or two more blocks.
  std::array<std::uint8_t, 128> tail{};
  const std::size_t rest = bytes.size() - 64 * full;
  std::copy(bytes.begin() + static_cast<std::ptrdiff_t>(64 * full), bytes.end(), tail.begin());
  tail[rest] = 0x80;
  const std::size_t tail_blocks = rest < 56 ? 1 : 2;
  const std::uint64_t bits = std::uint64_t(bytes.size()) * 8;
  for (int i = 0; i < 8; ++i) tail[64 * tail_blocks - 8 + i] = std::uint8_t(bits >> (8 * i));
  for (std::size_t i = 0; i < tail_blocks; ++i) md5_block(h, tail.data() + 64 * i);
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (std::uint32_t word : h)
    for (int i = 0; i < 4; ++i) {
      const auto byte = std::uint8_t(word >> (8 * i));
      out += kHex[byte >> 4];
      out += kHex[byte & 15];
    }
  return out;
}

}  // namespace stereocast
