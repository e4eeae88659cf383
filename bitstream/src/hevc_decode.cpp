// libavcodec's HEVC decoder, one per plane sequence. Slice threading (x265 codes wavefronts)
// keeps the output immediate: frame threading would hold pictures back by a frame per thread.
#include <cstring>

#include "hevc.h"

extern "C" {
#include <libavcodec/avcodec.h>
}

namespace stereocast::bitstream_internal {
namespace {

ParseError failed(std::string message) {
  return {StreamErrorId::kPlaneDecodeFailed, "HEVC picture " + std::move(message)};
}

void copy_plane(const std::uint8_t* from, int stride, bool wide, SamplePlane& to) {
  for (int y = 0; y < to.height(); ++y) {
    const std::uint8_t* row = from + static_cast<std::ptrdiff_t>(y) * stride;
    std::uint16_t* dst = to.row(y);
    if (wide) {
      std::memcpy(dst, row, static_cast<std::size_t>(to.width()) * 2);  // little-endian host
    } else {
      for (int x = 0; x < to.width(); ++x) dst[x] = row[x];
    }
  }
}

}  // namespace

struct HevcDecoder::Impl {
  AVCodecContext* context = nullptr;
  AVPacket* packet = nullptr;
  AVFrame* frame = nullptr;
  ~Impl() {
    avcodec_free_context(&context);
    av_packet_free(&packet);
    av_frame_free(&frame);
  }
};

HevcDecoder::HevcDecoder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
HevcDecoder::HevcDecoder(HevcDecoder&&) noexcept = default;
HevcDecoder& HevcDecoder::operator=(HevcDecoder&&) noexcept = default;
HevcDecoder::~HevcDecoder() = default;

Result<HevcDecoder> HevcDecoder::open(int threads) {
  quiet_codec_logs();
  const AVCodec* codec = avcodec_find_decoder(AV_CODEC_ID_HEVC);
  if (!codec) return Status{ErrorCode::kUnsupportedInput, "this FFmpeg has no HEVC decoder"};
  auto impl = std::make_unique<Impl>();
  AVCodecContext* d = impl->context = avcodec_alloc_context3(codec);
  impl->packet = av_packet_alloc();
  impl->frame = av_frame_alloc();
  if (!d || !impl->packet || !impl->frame)
    return Status{ErrorCode::kLimitExceeded, "out of memory"};
  d->thread_type = FF_THREAD_SLICE;
  d->thread_count = std::max(threads, 1);
  // Report damage instead of concealing it: a concealed picture would differ between decoders.
  d->err_recognition = AV_EF_EXPLODE;
  if (avcodec_open2(d, codec, nullptr) < 0)
    return Status{ErrorCode::kUnsupportedInput, "libavcodec's HEVC decoder does not open"};
  return HevcDecoder(std::move(impl));
}

ParseStatus HevcDecoder::decode(std::span<const std::uint8_t> data, const PictureFormat& format,
                                bool random_access, VideoPicture& out) {
  Impl& s = *impl_;
  if (random_access) avcodec_flush_buffers(s.context);
  // Limits before allocation (spec §11): a hostile SPS may declare any size HEVC allows, and
  // libavcodec would allocate its pictures before we see them. Only the view's size is
  // taken, with room for the alignment libavcodec adds to the width (up to 64 samples) and to
  // the coding blocks.
  s.context->max_pixels = std::int64_t{format.width + 128} * (format.height + 64);
  if (data.size() > std::size_t{1} << 30) return failed("too large");
  if (av_new_packet(s.packet, static_cast<int>(data.size())) < 0) return failed("out of memory");
  std::memcpy(s.packet->data, data.data(), data.size());
  const int sent = avcodec_send_packet(s.context, s.packet);
  av_packet_unref(s.packet);
  if (sent < 0) return failed("does not decode");
  if (avcodec_receive_frame(s.context, s.frame) < 0) return failed("gives no picture");
  AVFrame* f = s.frame;
  const AVPixelFormat expected = format.monochrome ? AV_PIX_FMT_GRAY10LE : AV_PIX_FMT_YUV420P;
  ParseStatus status;
  if (f->decode_error_flags != 0 || (f->flags & AV_FRAME_FLAG_CORRUPT) != 0)
    status = failed("decodes with errors");
  else if (f->width != format.width || f->height != format.height)
    status = failed("is " + std::to_string(f->width) + "x" + std::to_string(f->height) +
                    ", the view needs " + std::to_string(format.width) + "x" +
                    std::to_string(format.height));
  else if (f->format != expected)
    status = failed(format.monochrome ? "is not 10-bit 4:0:0" : "is not 8-bit 4:2:0");
  if (!status) {
    const bool wide = format.bit_depth > 8;
    out.bit_depth = format.bit_depth;
    // A picture of the size `out` already has reuses its storage (every sample is written):
    // fresh pages cost more than the copy.
    const auto sized = [](SamplePlane& p, int w, int h) {
      if (p.width() != w || p.height() != h) p = SamplePlane(w, h);
    };
    sized(out.y, format.width, format.height);
    copy_plane(f->data[0], f->linesize[0], wide, out.y);
    if (format.monochrome) {
      out.cb = out.cr = SamplePlane();
    } else {
      sized(out.cb, (format.width + 1) / 2, (format.height + 1) / 2);
      sized(out.cr, out.cb.width(), out.cb.height());
      copy_plane(f->data[1], f->linesize[1], wide, out.cb);
      copy_plane(f->data[2], f->linesize[2], wide, out.cr);
    }
  }
  av_frame_unref(f);
  // One access unit is one picture: anything more is not this profile's stream.
  if (!status && avcodec_receive_frame(s.context, s.frame) >= 0) {
    av_frame_unref(s.frame);
    status = failed("holds more than one picture");
  }
  return status;
}

}  // namespace stereocast::bitstream_internal
