// The image reader's structure checks (JPEG markers, PNG chunks) on arbitrary bytes: never
// read outside them.
#include <cstdint>
#include <span>

#include "image_structure.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)stereocast::common_internal::check_jpeg_markers(std::span(data, size), "fuzz");
  (void)stereocast::common_internal::check_png_chunks(std::span(data, size), "fuzz");
  return 0;
}
