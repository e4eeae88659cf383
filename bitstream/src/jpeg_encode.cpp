// JPEG texture encoding through libjpeg(-turbo): used by the writer only. The input is a
// valid Image the writer has checked, so libjpeg's error exit cannot be reached by data; it
// is still routed to a clean failure (an empty result).
#include <csetjmp>
#include <cstdio>
#include <cstdlib>

// jpeglib.h uses FILE and size_t without including their headers, so it follows <cstdio>.
// clang-format off
#include <jpeglib.h>
// clang-format on

#include "plane_coding.h"

namespace stereocast::bitstream_internal {
namespace {

struct EncodeErrorManager {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
};

[[noreturn]] void on_encode_error(j_common_ptr cinfo) {
  std::longjmp(reinterpret_cast<EncodeErrorManager*>(cinfo->err)->jump, 1);
}

bool compress(jpeg_compress_struct& cinfo, EncodeErrorManager& err, const Image& texture,
              int quality, unsigned char** buffer, unsigned long* size) {
  if (setjmp(err.jump)) return false;
  jpeg_mem_dest(&cinfo, buffer, size);
  cinfo.image_width = static_cast<JDIMENSION>(texture.width());
  cinfo.image_height = static_cast<JDIMENSION>(texture.height());
  cinfo.input_components = 3;
  cinfo.in_color_space = JCS_RGB;
  jpeg_set_defaults(&cinfo);  // YCbCr, 4:2:0, baseline Huffman
  jpeg_set_quality(&cinfo, quality, TRUE);
  cinfo.optimize_coding = TRUE;
  cinfo.dct_method = JDCT_ISLOW;
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(texture.row(static_cast<int>(cinfo.next_scanline)));
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  return true;
}

}  // namespace

std::vector<std::uint8_t> encode_texture_jpeg(const Image& texture, int quality) {
  jpeg_compress_struct cinfo{};
  EncodeErrorManager err;
  cinfo.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = on_encode_error;
  jpeg_create_compress(&cinfo);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  const bool ok = compress(cinfo, err, texture, quality, &buffer, &size);
  jpeg_destroy_compress(&cinfo);
  std::vector<std::uint8_t> out;
  if (ok && buffer) out.assign(buffer, buffer + size);
  std::free(buffer);
  return out;
}

}  // namespace stereocast::bitstream_internal
