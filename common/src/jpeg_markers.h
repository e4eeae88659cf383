// The marker structure of a JPEG file (internal to the image reader; fuzzed on its own).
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

}  // namespace stereocast::common_internal
