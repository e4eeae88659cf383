// The video profile's writer (spec §13): buffers a random-access period of units, chooses
// each view's δ mapping over it, feeds one HEVC encoder per plane sequence and lays out each
// unit's chunks once all its pictures are coded.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "stereocast/bitstream.h"

namespace stereocast::bitstream_internal {

// One unit ready for the stream: its AUHD chunk followed by its body.
struct CodedUnit {
  std::vector<std::uint8_t> bytes;
  bool random_access = false;
};

class VideoCoder {
 public:
  VideoCoder(const StreamOptions& options, std::vector<CodedUnit>& out);
  ~VideoCoder();

  // `unit` was checked by the writer. Codes the period once it is full.
  Status add(const AccessUnit& unit);
  // Codes what remains and flushes the encoders.
  Status finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The options' own checks (ranges of VideoOptions).
Status check_video_options(const VideoOptions& options);

}  // namespace stereocast::bitstream_internal
