#include "stereocast/frame_pattern.h"

namespace stereocast {

Result<FramePattern> FramePattern::parse(std::string_view text) {
  if (text.empty()) return Status(ErrorCode::kInvalidArgument, "an empty file name");
  FramePattern p;
  std::string* out = &p.prefix_;
  const auto bad = [&](std::size_t at, const std::string& why) {
    return Status(ErrorCode::kInvalidArgument,
                  "file pattern '" + std::string(text) + "': " + why + " at character " +
                      std::to_string(at + 1) +
                      " (a pattern holds at most one %d or %0Nd, N = 1..9; write %% for a "
                      "literal %)");
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      *out += text[i];
      continue;
    }
    const std::size_t at = i;
    if (i + 1 < text.size() && text[i + 1] == '%') {
      *out += '%';
      ++i;
      continue;
    }
    int digits = 0;
    if (i + 3 < text.size() && text[i + 1] == '0' && text[i + 2] >= '1' && text[i + 2] <= '9' &&
        text[i + 3] == 'd') {
      digits = text[i + 2] - '0';
      i += 3;
    } else if (i + 1 < text.size() && text[i + 1] == 'd') {
      i += 1;
    } else {
      return bad(at, "'%' not followed by d, 0Nd or %");
    }
    if (p.numbered_) return bad(at, "a second number field");
    p.numbered_ = true;
    p.digits_ = digits;
    out = &p.suffix_;
  }
  return p;
}

std::string FramePattern::path(std::int64_t number) const {
  if (!numbered_) return prefix_;
  std::string digits = std::to_string(number < 0 ? 0 : number);
  if (int(digits.size()) < digits_) digits.insert(0, std::size_t(digits_) - digits.size(), '0');
  return prefix_ + digits + suffix_;
}

}  // namespace stereocast
