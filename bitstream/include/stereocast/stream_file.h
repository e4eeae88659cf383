// Reading a stream from a file or standard input (the tools' input), in pieces.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "stereocast/status.h"

namespace stereocast {

// A stream's bytes as they arrive. open() refuses a path that is not a regular file (a
// directory, a device such as /dev/zero, a FIFO) by name, before reading; "-" is standard
// input. read() checks the signature (spec/bitstream.md §2.1) as soon as its bytes are in:
// kCorruptStream naming `bad_signature` after at most 8 bytes of anything else.
class StreamFile {
 public:
  static Result<StreamFile> open(const std::string& path);
  StreamFile(StreamFile&&) noexcept;
  StreamFile& operator=(StreamFile&&) noexcept;
  ~StreamFile();

  // Up to buffer.size() bytes (fewer near the end, or while the signature is incomplete);
  // 0 at the end of input. kIoError when the read fails.
  Result<std::size_t> read(std::span<std::uint8_t> buffer);
  bool at_end() const;
  const std::string& name() const { return name_; }

 private:
  StreamFile() = default;
  std::FILE* file_ = nullptr;
  bool owned_ = false;
  std::string name_;
  bool checked_ = false;            // the whole signature has been read and matched
  std::vector<std::uint8_t> head_;  // the signature bytes read so far
};

// The whole of a stream file ("-" = standard input), read through StreamFile.
Result<std::vector<std::uint8_t>> read_stream_file(const std::string& path);

}  // namespace stereocast
