// libFuzzer target for the stream readers: any input must be read without a crash, a
// sanitizer report, a hang or an allocation beyond the limits below.
#include <cstddef>
#include <cstdint>
#include <span>

#include "stereocast/bitstream.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stereocast;
  ReadLimits limits;
  limits.max_width = limits.max_height = 1024;
  limits.max_views = 4;
  limits.max_chunk_bytes = 16u << 20;
  limits.max_unit_bytes = 64u << 20;
  const std::span<const std::uint8_t> bytes(data, size);
  (void)read_stream(bytes, limits);
  // The incremental reader, tuned in mid-stream and fed in uneven pieces.
  StreamReader reader(limits, StartMode::kMidStream);
  std::size_t at = 0, piece = 1;
  while (at < size) {
    const std::size_t n = std::min(piece, size - at);
    reader.push(bytes.subspan(at, n));
    while (reader.next()) {
    }
    at += n;
    piece = piece * 3 + 1;
  }
  reader.close();
  while (reader.next()) {
  }
  return 0;
}
