// Cutting an elementary stereocast stream into its units as a muxer needs them
// (spec/containers.md §2): each unit's bytes with whatever precedes it (the signature), where
// view 0's texture data lies, and the few header fields a container track needs. It checks
// framing and CRCs only: the writer that made the bytes is trusted for the rest.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "stereocast/access_unit.h"
#include "stereocast/status.h"

namespace stereocast::bitstream_internal {

struct ElementaryUnit {
  std::vector<std::uint8_t> bytes;  // from the previous unit's end to this unit's end
  std::uint64_t index = 0;
  std::int64_t timestamp = 0;
  bool random_access = false;
  // View 0's TXTR data (the HEVC access unit in the video profile), within `bytes`.
  std::size_t picture_offset = 0, picture_length = 0;
  int width = 0, height = 0;  // view 0's
};

class ElementarySplitter {
 public:
  void push(std::span<const std::uint8_t> bytes);
  // The next complete unit, nothing while it is incomplete; kCorruptStream for bytes that are
  // not a stream, kUnsupportedInput for a second stream (a container carries one).
  Result<std::optional<ElementaryUnit>> next();
  // No more bytes: kCorruptStream when some are left that make no unit.
  Status finish() const;
  std::optional<int> profile() const { return profile_; }
  TimeBase time_base() const { return time_base_; }

 private:
  std::vector<std::uint8_t> pending_;
  std::uint64_t consumed_ = 0;  // bytes of the stream before pending_
  bool signature_seen_ = false;
  std::optional<int> profile_;
  TimeBase time_base_;
};

}  // namespace stereocast::bitstream_internal
