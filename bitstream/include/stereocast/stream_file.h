// Reading a stream from a file, standard input or a live transport (the tools' input), in
// pieces, whatever carries it: a .scast file, or MPEG-TS, Matroska or MP4 (spec/containers.md),
// sniffed by their first bytes; a URL (udp://, rtp://, srt://) is a live MPEG-TS.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "stereocast/container.h"
#include "stereocast/status.h"

namespace stereocast {

// A stream's bytes as they arrive. open() refuses a path that is not a regular file (a
// directory, a device such as /dev/zero, a FIFO) by name, before reading; "-" is standard
// input. It reads the first kSniffBytes to tell a container (whose elementary stream read()
// then gives, byte for byte) from a .scast stream, whose signature (spec/bitstream.md §2.1)
// read() checks: kCorruptStream naming `bad_signature` for anything else. A URL is opened as
// a live transport, waiting up to options.wait_seconds for the sender (kIoError after).
class StreamFile {
 public:
  static Result<StreamFile> open(const std::string& path, const ContainerReadOptions& options = {});
  StreamFile(StreamFile&&) noexcept;
  StreamFile& operator=(StreamFile&&) noexcept;
  ~StreamFile();

  // Up to buffer.size() bytes (fewer near the end, or while the signature is incomplete);
  // 0 at the end of input. kIoError when the read fails.
  Result<std::size_t> read(std::span<std::uint8_t> buffer);
  bool at_end() const;
  const std::string& name() const { return name_; }
  Container container() const { return container_kind_; }
  // What the transport told (latency, damage); null for a .scast input. Shared, so that a
  // tool keeps it after handing the file to a Decoder.
  std::shared_ptr<const TransportLog> transport() const;

 private:
  StreamFile() = default;
  std::FILE* file_ = nullptr;
  bool owned_ = false;
  std::string name_;
  bool checked_ = false;            // the whole signature has been read and matched
  std::vector<std::uint8_t> head_;  // the sniffed bytes, handed out first
  std::size_t head_pos_ = 0;
  Container container_kind_ = Container::kScast;
  std::unique_ptr<ContainerReader> container_;
};

// The whole of a stream file ("-" = standard input), read through StreamFile: a container's
// elementary stream.
Result<std::vector<std::uint8_t>> read_stream_file(const std::string& path);

}  // namespace stereocast
