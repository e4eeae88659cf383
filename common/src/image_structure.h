// The structure of the image files whose decoders paper over damage (internal to the image
// reader; fuzzed on its own): checked on the file's bytes before OpenImageIO decodes them.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "stereocast/status.h"

namespace stereocast::common_internal {

// The segments up to the first scan (SOS) must be whole, and an end of image (EOI) must follow
// it. libjpeg decodes a truncated file to grey rows with only a warning, which OpenImageIO
// drops; entropy-coded data stuffs every 0xFF, so FF D9 after the first SOS is the real EOI.
// kUnsupportedFormat naming `name` when not.
Status check_jpeg_markers(std::span<const std::uint8_t> bytes, const std::string& name);

// The chunk structure of a PNG file: the signature, then whole chunks (length, type, data,
// CRC) up to IEND. A truncated PNG makes libpng longjmp out of OpenImageIO's reader, which
// leaks; refused here first. kUnsupportedFormat naming `name` when not.
Status check_png_chunks(std::span<const std::uint8_t> bytes, const std::string& name);

}  // namespace stereocast::common_internal
