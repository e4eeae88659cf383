#include <zstd.h>

#include "plane_coding.h"

namespace stereocast::bitstream_internal {

std::vector<std::uint8_t> zstd_compress(std::span<const std::uint8_t> raw, int level) {
  std::vector<std::uint8_t> out(ZSTD_compressBound(raw.size()));
  const std::size_t n = ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), level);
  // Compressing into a buffer of ZSTD_compressBound bytes cannot fail.
  out.resize(ZSTD_isError(n) ? 0 : n);
  return out;
}

ParseStatus check_zstd_frame(std::span<const std::uint8_t> frame, std::uint64_t expected) {
  std::uint64_t declared = 0;
  if (auto e = check_zstd_frame_within(frame, expected, declared)) return e;
  if (declared != expected)
    return ParseError{StreamErrorId::kPlaneDecodeFailed,
                      "zstd frame declares " + std::to_string(declared) +
                          " bytes, the plane needs " + std::to_string(expected)};
  return std::nullopt;
}

ParseStatus check_zstd_frame_within(std::span<const std::uint8_t> frame, std::uint64_t most,
                                    std::uint64_t& declared) {
  const auto fail = [](const std::string& what) {
    return ParseError{StreamErrorId::kPlaneDecodeFailed, what};
  };
  const unsigned long long size = ZSTD_getFrameContentSize(frame.data(), frame.size());
  if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN)
    return fail("zstd frame without a valid content size");
  if (size > most)
    return fail("zstd frame declares " + std::to_string(size) + " bytes, more than the " +
                std::to_string(most) + " the plane can hold");
  declared = size;
  const std::size_t frame_size = ZSTD_findFrameCompressedSize(frame.data(), frame.size());
  if (ZSTD_isError(frame_size) || frame_size != frame.size())
    return fail("plane data is not exactly one zstd frame");
  return std::nullopt;
}

ParseStatus zstd_decompress_exact(std::span<const std::uint8_t> frame,
                                  std::span<std::uint8_t> out) {
  const auto fail = [](const std::string& what) {
    return ParseError{StreamErrorId::kPlaneDecodeFailed, what};
  };
  if (auto e = check_zstd_frame(frame, out.size())) return e;
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), frame.data(), frame.size());
  if (ZSTD_isError(n)) return fail(std::string("zstd: ") + ZSTD_getErrorName(n));
  if (n != out.size()) return fail("zstd frame decoded to fewer bytes than declared");
  return std::nullopt;
}

}  // namespace stereocast::bitstream_internal
