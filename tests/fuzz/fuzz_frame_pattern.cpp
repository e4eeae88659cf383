// The file-pattern parser on arbitrary text: never a crash, and an accepted pattern's names
// hold the number in decimal and nothing the pattern did not spell (no printf expansion).
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "stereocast/frame_pattern.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const stereocast::Result<stereocast::FramePattern> pattern =
      stereocast::FramePattern::parse(text);
  if (!pattern.ok()) return 0;
  for (const std::int64_t n : {std::int64_t{0}, std::int64_t{7}, std::int64_t{123456789012}}) {
    const std::string path = pattern->path(n);
    // At most the pattern's own characters, with one field of up to 12 digits for it.
    if (path.size() > size + 12) std::abort();
    if (pattern->numbered() && path.find(std::to_string(n)) == std::string::npos) std::abort();
  }
  return 0;
}
