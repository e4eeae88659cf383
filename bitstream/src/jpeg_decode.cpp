// JPEG texture decoding through libjpeg(-turbo), wrapped so that no libjpeg error escapes:
// its error_exit longjmps back here, and its warnings (corrupt data it would paper over) are
// errors too, so a damaged plane is reported rather than decoded to something plausible.
#include <csetjmp>
#include <cstdio>

// jpeglib.h uses FILE and size_t without including their headers, so it follows <cstdio>.
// clang-format off
#include <jpeglib.h>
// clang-format on

#include "plane_coding.h"

namespace stereocast::bitstream_internal {
namespace {

struct ErrorManager {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  bool warned = false;
  char message[JMSG_LENGTH_MAX] = {};
};

[[noreturn]] void on_error(j_common_ptr cinfo) {
  auto* e = reinterpret_cast<ErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, e->message);
  std::longjmp(e->jump, 1);
}

void on_message(j_common_ptr cinfo, int level) {
  auto* e = reinterpret_cast<ErrorManager*>(cinfo->err);
  if (level < 0 && !e->warned) {  // a warning: the data is damaged
    e->warned = true;
    (*cinfo->err->format_message)(cinfo, e->message);
  }
}

ParseError failure(const std::string& what) { return {StreamErrorId::kPlaneDecodeFailed, what}; }

// Everything between setjmp and the end lives in `cinfo` (no C++ objects with destructors),
// so the longjmp skips nothing that needs cleaning up.
bool decode_into(jpeg_decompress_struct& cinfo, ErrorManager& err,
                 std::span<const std::uint8_t> data, Image& texture, std::string& why) {
  if (setjmp(err.jump)) {
    why = err.message;
    return false;
  }
  jpeg_mem_src(&cinfo, data.data(), static_cast<unsigned long>(data.size()));
  if (jpeg_read_header(&cinfo, TRUE) != JPEG_HEADER_OK) {
    why = "no JPEG image";
    return false;
  }
  if (cinfo.image_width != static_cast<JDIMENSION>(texture.width()) ||
      cinfo.image_height != static_cast<JDIMENSION>(texture.height())) {
    why = "JPEG is " + std::to_string(cinfo.image_width) + "x" +
          std::to_string(cinfo.image_height) + ", the view " + std::to_string(texture.width()) +
          "x" + std::to_string(texture.height());
    return false;
  }
  if (cinfo.num_components != 3 || cinfo.progressive_mode || cinfo.arith_code) {
    why = "JPEG is not baseline/extended sequential Huffman with 3 components";
    return false;
  }
  cinfo.out_color_space = JCS_RGB;
  cinfo.dct_method = JDCT_ISLOW;
  cinfo.do_fancy_upsampling = TRUE;
  jpeg_start_decompress(&cinfo);
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = texture.row(static_cast<int>(cinfo.output_scanline));
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  if (err.warned) {
    why = err.message;
    return false;
  }
  return true;
}

}  // namespace

ParseStatus decode_texture_jpeg(std::span<const std::uint8_t> data, Image& texture) {
  jpeg_decompress_struct cinfo{};
  ErrorManager err;
  cinfo.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = on_error;
  err.mgr.emit_message = on_message;
  jpeg_create_decompress(&cinfo);
  std::string why;
  const bool ok = decode_into(cinfo, err, data, texture, why);
  jpeg_destroy_decompress(&cinfo);
  if (!ok) return failure("JPEG: " + why);
  return std::nullopt;
}

}  // namespace stereocast::bitstream_internal
