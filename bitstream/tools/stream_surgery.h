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

void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v);
void put_u64(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v);

}  // namespace stereocast::conformance
