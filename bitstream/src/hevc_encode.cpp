// x265 through libavcodec's libx265 wrapper: one encoder per plane sequence, closed GOPs of a
// fixed length, no B pictures (so decode order is presentation order), parameter sets repeated
// before every IDR picture so that a receiver can start at any random-access unit.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>

#include "hevc.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

namespace stereocast::bitstream_internal {

// Even sizes for 4:2:0, and at least 64: x265 3.5's lookahead overruns its buffers on some
// smaller pictures (48x64, 46x38, ...).
int picture_side(int view_side) { return std::max(64, view_side + (view_side & 1)); }
PictureFormat texture_picture_format(int view_width, int view_height) {
  return {picture_side(view_width), picture_side(view_height), false, 8};
}
PictureFormat delta_picture_format(int view_width, int view_height) {
  return {picture_side(view_width), picture_side(view_height), true, 10};
}

// libavcodec and x265 print to stderr; the library reports through Status instead. An
// application that chose a log level of its own keeps it.
void quiet_codec_logs() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_QUIET);
  });
}

namespace {

std::string av_error(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

}  // namespace

struct HevcEncoder::Impl {
  HevcEncoderConfig config;
  AVCodecContext* context = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  std::int64_t next_frame = 0;
  bool flushed = false;
  ~Impl() {
    avcodec_free_context(&context);
    av_frame_free(&frame);
    av_packet_free(&packet);
  }
};

HevcEncoder::HevcEncoder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
HevcEncoder::HevcEncoder(HevcEncoder&&) noexcept = default;
HevcEncoder& HevcEncoder::operator=(HevcEncoder&&) noexcept = default;
HevcEncoder::~HevcEncoder() = default;

Result<HevcEncoder> HevcEncoder::open(const HevcEncoderConfig& c) {
  quiet_codec_logs();
  const AVCodec* codec = avcodec_find_encoder_by_name("libx265");
  if (!codec) return Status{ErrorCode::kUnsupportedInput, "this FFmpeg has no libx265 encoder"};
  auto impl = std::make_unique<Impl>();
  impl->config = c;
  AVCodecContext* e = impl->context = avcodec_alloc_context3(codec);
  impl->frame = av_frame_alloc();
  impl->packet = av_packet_alloc();
  if (!e || !impl->frame || !impl->packet)
    return Status{ErrorCode::kLimitExceeded, "out of memory"};
  const PictureFormat& f = c.format;
  e->width = f.width;
  e->height = f.height;
  e->pix_fmt = f.monochrome ? AV_PIX_FMT_GRAY10LE : AV_PIX_FMT_YUV420P;
  e->time_base = {c.fps_denominator, c.fps_numerator};
  e->framerate = {c.fps_numerator, c.fps_denominator};
  e->gop_size = c.gop_frames;
  e->max_b_frames = 0;
  // Texture: BT.709, limited range (what players assume for HD); δ codes use the full range.
  e->color_primaries = AVCOL_PRI_BT709;
  e->color_trc = AVCOL_TRC_BT709;
  e->colorspace = f.monochrome ? AVCOL_SPC_UNSPECIFIED : AVCOL_SPC_BT709;
  e->color_range = f.monochrome ? AVCOL_RANGE_JPEG : AVCOL_RANGE_MPEG;
  e->chroma_sample_location = AVCHROMA_LOC_LEFT;
  if (c.bitrate > 0) e->bit_rate = static_cast<std::int64_t>(c.bitrate);
  if (c.threads > 0) e->thread_count = c.threads;
  const std::string gop = std::to_string(c.gop_frames);
  std::string params = "bframes=0:keyint=" + gop + ":min-keyint=" + gop +
                       ":scenecut=0:open-gop=0:repeat-headers=1:info=0:log-level=none";
  if (c.threads > 0) params += ":pools=" + std::to_string(c.threads);
  if (c.bitrate > 0) {
    // A broadcast channel's buffer: one random-access period at the rate. It also holds the
    // rate to its target over a short programme, where plain ABR starts low.
    const long kbps = std::max(1L, std::lround(c.bitrate / 1000));
    const long buffer = std::max(
        1L, std::lround(c.bitrate / 1000 * c.gop_frames * c.fps_denominator / c.fps_numerator));
    params += ":vbv-maxrate=" + std::to_string(kbps) + ":vbv-bufsize=" + std::to_string(buffer);
  }
  av_opt_set(e->priv_data, "preset", c.preset.c_str(), 0);
  if (c.tune_psnr) av_opt_set(e->priv_data, "tune", "psnr", 0);
  av_opt_set(e->priv_data, "x265-params", params.c_str(), 0);
  av_opt_set_int(e->priv_data, "forced-idr", 1, 0);
  if (c.bitrate <= 0) av_opt_set_double(e->priv_data, "crf", c.crf, 0);
  if (const int r = avcodec_open2(e, codec, nullptr); r < 0)
    return Status{ErrorCode::kUnsupportedInput, "x265 refused a " + std::to_string(f.width) + "x" +
                                                    std::to_string(f.height) +
                                                    " plane sequence: " + av_error(r)};
  AVFrame* frame = impl->frame;
  frame->format = e->pix_fmt;
  frame->width = f.width;
  frame->height = f.height;
  if (av_frame_get_buffer(frame, 0) < 0) return Status{ErrorCode::kLimitExceeded, "out of memory"};
  return HevcEncoder(std::move(impl));
}

namespace {

void copy_plane(const SamplePlane& from, bool wide, std::uint8_t* to, int stride) {
  for (int y = 0; y < from.height(); ++y) {
    const std::uint16_t* src = from.row(y);
    std::uint8_t* row = to + static_cast<std::ptrdiff_t>(y) * stride;
    if (wide) {
      std::memcpy(row, src, static_cast<std::size_t>(from.width()) * 2);  // little-endian host
    } else {
      for (int x = 0; x < from.width(); ++x) row[x] = static_cast<std::uint8_t>(src[x]);
    }
  }
}

}  // namespace

Status HevcEncoder::send(const VideoPicture& picture, bool random_access) {
  Impl& s = *impl_;
  if (s.flushed) return {ErrorCode::kInvalidArgument, "picture after the encoder's flush"};
  AVFrame* frame = s.frame;
  if (av_frame_make_writable(frame) < 0) return {ErrorCode::kLimitExceeded, "out of memory"};
  const bool wide = s.config.format.bit_depth > 8;
  copy_plane(picture.y, wide, frame->data[0], frame->linesize[0]);
  if (!s.config.format.monochrome) {
    copy_plane(picture.cb, wide, frame->data[1], frame->linesize[1]);
    copy_plane(picture.cr, wide, frame->data[2], frame->linesize[2]);
  }
  frame->pts = s.next_frame++;
  frame->pict_type = random_access ? AV_PICTURE_TYPE_I : AV_PICTURE_TYPE_NONE;
  if (const int r = avcodec_send_frame(s.context, frame); r < 0)
    return {ErrorCode::kUnsupportedInput, "x265 failed on a picture: " + av_error(r)};
  return {};
}

Status HevcEncoder::flush() {
  if (impl_->flushed) return {};
  impl_->flushed = true;
  if (const int r = avcodec_send_frame(impl_->context, nullptr); r < 0)
    return {ErrorCode::kUnsupportedInput, "x265 failed at the end: " + av_error(r)};
  return {};
}

std::optional<HevcPacket> HevcEncoder::receive() {
  Impl& s = *impl_;
  if (avcodec_receive_packet(s.context, s.packet) < 0) return std::nullopt;
  HevcPacket out;
  out.data.assign(s.packet->data, s.packet->data + s.packet->size);
  out.frame = s.packet->pts;
  out.random_access = (s.packet->flags & AV_PKT_FLAG_KEY) != 0;
  av_packet_unref(s.packet);
  return out;
}

}  // namespace stereocast::bitstream_internal
