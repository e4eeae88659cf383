// File names that number the frames of a sequence, e.g. `left_%04d.png`.
//
// The rule (README, "Sequences"): a pattern holds at most one number field, `%d` or `%0Nd`
// with N in 1..9 (zero-padded to N digits); `%%` is a literal '%'; a '%' followed by anything
// else is an error. The number is formatted here, never by printf, so no pattern can read or
// write memory, and a name holding '%' is written `%%`.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "stereocast/status.h"

namespace stereocast {

class FramePattern {
 public:
  // kInvalidArgument naming the offending '%' and its position; an empty pattern is an error.
  static Result<FramePattern> parse(std::string_view text);

  // True when the pattern has a number field (a sequence); false for a single file.
  bool numbered() const { return numbered_; }
  // The file name of frame `number` (>= 0); for a pattern without a field, the name itself
  // (with each `%%` made '%').
  std::string path(std::int64_t number) const;

 private:
  std::string prefix_, suffix_;
  int digits_ = 0;  // zero-padding width; 0 for plain %d
  bool numbered_ = false;
};

}  // namespace stereocast
