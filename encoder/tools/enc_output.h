// Where stereocast-enc's stream goes: a .scast file (written whole at the end, as before), or
// a container or live transport (spec/containers.md) fed unit by unit as the writer codes.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "stereocast/bitstream.h"
#include "stereocast/container.h"

namespace stereocast::enc_tool {

class ProgrammeOutput {
 public:
  // `forced` is --container (empty: by the path's extension; a URL is a live MPEG-TS).
  // kInvalidArgument for an unknown container or extension, kIoError when the output cannot
  // be opened (a URL that cannot be reached).
  static Result<ProgrammeOutput> open(const std::string& path, const std::string& forced,
                                      const std::string& send_log);
  // After each StreamWriter::add: a container takes what the writer has ready.
  Status after_add(StreamWriter& writer);
  // The end: the rest of the stream written, the container closed; the stream's bytes.
  Result<std::uint64_t> finish(StreamWriter& writer);
  bool live() const { return live_; }

 private:
  std::string path_;
  std::optional<ContainerWriter> container_;
  std::uint64_t bytes_ = 0;
  bool live_ = false;
};

}  // namespace stereocast::enc_tool
