// The image reader's JPEG marker check on arbitrary bytes: never reads outside them.
#include <cstdint>
#include <span>

#include "jpeg_markers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)stereocast::common_internal::check_jpeg_markers(std::span(data, size), "fuzz");
  return 0;
}
