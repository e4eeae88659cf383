// libFuzzer target for the container readers (spec/containers.md): any bytes that sniff as
// MPEG-TS, Matroska or MP4 must be demuxed without a crash, a sanitizer report or a hang, and
// what comes out goes through the stream reader as any elementary stream would.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>
#include <vector>

#include "stereocast/bitstream.h"
#include "stereocast/container.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stereocast;
  const std::size_t head_size = std::min(size, kSniffBytes);
  const std::optional<Container> kind = sniff_container({data, head_size});
  if (!kind || *kind == Container::kScast) return 0;
  std::FILE* file = fmemopen(const_cast<std::uint8_t*>(data), size, "rb");
  if (!file) return 0;
  std::fseek(file, static_cast<long>(head_size), SEEK_SET);  // what StreamFile sniffed
  std::vector<std::uint8_t> stream;
  {
    Result<ContainerReader> reader = ContainerReader::open_file(
        file, true, std::vector<std::uint8_t>(data, data + head_size), *kind, "fuzz");
    std::vector<std::uint8_t> piece(1 << 16);
    while (reader.ok() && stream.size() < (std::size_t{64} << 20)) {
      const Result<std::size_t> n = reader->read(piece);
      if (!n.ok() || *n == 0) break;
      stream.insert(stream.end(), piece.begin(), piece.begin() + static_cast<std::ptrdiff_t>(*n));
    }
  }
  std::fclose(file);
  ReadLimits limits;
  limits.max_width = limits.max_height = 1024;
  limits.max_views = 4;
  limits.max_chunk_bytes = 16u << 20;
  limits.max_unit_bytes = 64u << 20;
  (void)read_stream(stream, limits);
  return 0;
}
