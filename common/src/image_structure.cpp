#include "image_structure.h"

#include <algorithm>

namespace stereocast::common_internal {

Status check_jpeg_markers(std::span<const std::uint8_t> bytes, const std::string& name) {
  const auto damaged = [&](const std::string& why) {
    return Status(ErrorCode::kUnsupportedFormat, "JPEG '" + name + "' is damaged: " + why);
  };
  if (bytes.size() < 2 || bytes[0] != 0xFF || bytes[1] != 0xD8)
    return damaged("it does not start with a start-of-image marker");
  std::size_t at = 2;  // after SOI
  while (true) {
    while (at + 1 < bytes.size() && bytes[at] == 0xFF && bytes[at + 1] == 0xFF) ++at;  // fill
    if (at + 4 > bytes.size()) return damaged("it ends inside its headers");
    if (bytes[at] != 0xFF) return damaged("no marker at byte " + std::to_string(at));
    const std::uint8_t marker = bytes[at + 1];
    const std::size_t length = std::size_t(bytes[at + 2]) << 8 | bytes[at + 3];
    if (length < 2 || length > bytes.size() - at - 2)
      return damaged("a segment runs past the end of the file");
    at += 2 + length;
    if (marker == 0xDA) break;  // SOS: entropy-coded data follows
  }
  for (std::size_t i = at; i + 1 < bytes.size(); ++i)
    if (bytes[i] == 0xFF && bytes[i + 1] == 0xD9) return Status::Ok();
  return damaged("it is truncated (no end-of-image marker after its data)");
}

Status check_png_chunks(std::span<const std::uint8_t> bytes, const std::string& name) {
  const auto damaged = [&](const std::string& why) {
    return Status(ErrorCode::kUnsupportedFormat, "PNG '" + name + "' is damaged: " + why);
  };
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() < 8 || !std::equal(kSignature, kSignature + 8, bytes.begin()))
    return damaged("it does not start with the PNG signature");
  std::size_t at = 8;
  while (true) {
    if (bytes.size() - at < 12) return damaged("it is truncated (it ends before its IEND chunk)");
    const std::uint64_t length = std::uint64_t(bytes[at]) << 24 |
                                 std::uint64_t(bytes[at + 1]) << 16 |
                                 std::uint64_t(bytes[at + 2]) << 8 | bytes[at + 3];
    const bool end = std::equal(bytes.begin() + std::ptrdiff_t(at + 4),
                                bytes.begin() + std::ptrdiff_t(at + 8), "IEND");
    if (length > bytes.size() - at - 12)
      return damaged("it is truncated (a chunk runs past the end of the file)");
    at += 12 + std::size_t(length);
    if (end) return Status::Ok();
  }
}

}  // namespace stereocast::common_internal
