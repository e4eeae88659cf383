// Editing valid streams chunk by chunk, to build the invalid conformance streams and test
// cases: split a stream into chunks, change them, and serialise again with fresh CRCs.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace stereocast::conformance {

struct EditableChunk {
  std::array<char, 4> type{};
  std::vector<std::uint8_t> payload;
  bool keep_crc = false;  // serialise `crc` as is instead of the correct CRC
  std::uint32_t crc = 0;
};

struct EditableStream {
  std::vector<std::uint8_t> signature;
  std::vector<EditableChunk> chunks;

  // Splits a well-formed stream (as StreamWriter makes). Asserts on anything else.
  static EditableStream split(std::span<const std::uint8_t> bytes);
  // Recomputes every AUHD's body_bytes from the chunks that follow it up to the next SYNC.
  void fix_unit_sizes();
  std::vector<std::uint8_t> join() const;
  // Index of the n-th chunk of a type (n counts from 0), or -1.
  int find(const char* type, int n = 0) const;
  // Byte offset at which chunk i starts in join().
  std::size_t offset_of(int i) const;
};

// zstd frames (RFC 8878) declaring their content size, built without compressing: `content`
// in raw blocks, or `size` copies of `byte` in RLE blocks (4 bytes per 128 KiB of content), so
// that planes of any size cost neither time nor memory to write.
std::vector<std::uint8_t> zstd_raw_frame(std::span<const std::uint8_t> content);
std::vector<std::uint8_t> zstd_rle_frame(std::uint64_t size, std::uint8_t byte);

// A valid stream of one access unit of `views` views of width x height: black lossless
// textures and δ = 1 at every sample, without prediction, in RLE frames (a 16384x16384 view
// takes 42 KB). `delta_content`, when given, replaces the δ planes' zstd content (mask, low
// and high bytes of spec §7.1), e.g. to set a padding bit.
std::vector<std::uint8_t> uniform_stream(std::uint32_t width, std::uint32_t height, int views,
                                         std::span<const std::uint8_t> delta_content = {});

void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v);
void put_u64(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v);

}  // namespace stereocast::conformance
