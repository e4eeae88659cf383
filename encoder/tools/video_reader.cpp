#include "video_reader.h"

#include <cstring>
#include <utility>

#include "stereocast/input_file.h"
#include "stereocast/limits.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

namespace stereocast::enc_tool {

namespace {

std::string av_error_text(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

struct FormatCloser {
  void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
struct CodecCloser {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameCloser {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketCloser {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct ScaleCloser {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

// A sample of `bits` bits as 8 bits, rounded: round(v·255/(2^bits − 1)).
std::uint8_t to_8_bits(unsigned v, int bits) {
  const unsigned top = (1u << bits) - 1;
  return static_cast<std::uint8_t>((std::uint64_t(v) * 255 + top / 2) / top);
}

}  // namespace

struct VideoReader::State {
  std::string path;
  std::unique_ptr<AVFormatContext, FormatCloser> format;
  std::unique_ptr<AVCodecContext, CodecCloser> codec;
  std::unique_ptr<AVFrame, FrameCloser> frame;
  std::unique_ptr<AVPacket, PacketCloser> packet;
  std::unique_ptr<SwsContext, ScaleCloser> scale;
  int scale_format = AV_PIX_FMT_NONE;   // the source format `scale` was made for
  std::vector<std::uint8_t> converted;  // RGB24 or RGB48 rows from swscale
  int stream = -1;
  AVRational time_base{1, 1}, rate{0, 1};
  std::int64_t decoded = 0;
  bool flushed = false;

  Status fail(const std::string& what) const {
    return Status(ErrorCode::kUnsupportedFormat,
                  path + ": frame " + std::to_string(decoded) + ": " + what);
  }
  Status convert(const AVFrame& f, Image& rgb);
};

VideoReader::VideoReader(std::unique_ptr<State> state) : state_(std::move(state)) {}
VideoReader::~VideoReader() = default;

Result<std::unique_ptr<VideoReader>> VideoReader::open(const std::string& path) {
  STEREOCAST_RETURN_IF_ERROR(check_regular_file(path, "video"));
  // FFmpeg's own messages would repeat ours; damage it conceals is not an error to us.
  av_log_set_level(AV_LOG_FATAL);
  auto s = std::make_unique<State>();
  s->path = path;
  const auto unsupported = [&](const std::string& what) {
    return Status(ErrorCode::kUnsupportedFormat, path + ": " + what);
  };
  AVFormatContext* format = nullptr;
  if (const int r = avformat_open_input(&format, path.c_str(), nullptr, nullptr); r < 0)
    return unsupported("not a video or image file FFmpeg reads (" + av_error_text(r) + ")");
  s->format.reset(format);
  if (const int r = avformat_find_stream_info(format, nullptr); r < 0)
    return unsupported("cannot read its streams (" + av_error_text(r) + ")");
  const AVCodec* decoder = nullptr;
  s->stream = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  if (s->stream == AVERROR_STREAM_NOT_FOUND) return unsupported("has no video stream");
  if (s->stream < 0 || !decoder)
    return unsupported("no decoder for its video stream (" + av_error_text(s->stream) + ")");
  const AVStream& stream = *format->streams[s->stream];
  const AVCodecParameters& parameters = *stream.codecpar;
  if (!limits::side_ok(parameters.width, parameters.height))
    return Status(ErrorCode::kLimitExceeded,
                  path + ": frames of " + std::to_string(parameters.width) + "x" +
                      std::to_string(parameters.height) + "; a view's sides must be 1.." +
                      std::to_string(limits::kMaxSide));
  s->codec.reset(avcodec_alloc_context3(decoder));
  s->frame.reset(av_frame_alloc());
  s->packet.reset(av_packet_alloc());
  if (!s->codec || !s->frame || !s->packet)
    return Status(ErrorCode::kLimitExceeded, path + ": out of memory opening the decoder");
  if (const int r = avcodec_parameters_to_context(s->codec.get(), &parameters); r < 0)
    return unsupported("bad codec parameters (" + av_error_text(r) + ")");
  s->codec->thread_count = 0;  // FFmpeg's decoders are bit-exact for any thread count
  if (const int r = avcodec_open2(s->codec.get(), decoder, nullptr); r < 0)
    return unsupported(std::string("cannot open the ") + decoder->name + " decoder (" +
                       av_error_text(r) + ")");
  s->time_base = stream.time_base;
  s->rate = stream.avg_frame_rate.num > 0 ? stream.avg_frame_rate : stream.r_frame_rate;
  std::unique_ptr<VideoReader> reader(new VideoReader(std::move(s)));
  reader->width_ = parameters.width;
  reader->height_ = parameters.height;
  reader->frame_count_ = stream.nb_frames > 0 ? stream.nb_frames : -1;
  if (reader->state_->rate.num > 0 && reader->state_->rate.den > 0)
    reader->rate_num_ = reader->state_->rate.num, reader->rate_den_ = reader->state_->rate.den;
  return reader;
}

Status VideoReader::State::convert(const AVFrame& f, Image& rgb) {
  const auto pixels = static_cast<AVPixelFormat>(f.format);
  const AVPixFmtDescriptor* desc = av_pix_fmt_desc_get(pixels);
  if (!desc || (desc->flags & AV_PIX_FMT_FLAG_HWACCEL))
    return fail("a pixel format this reader cannot convert");
  const int w = f.width, h = f.height;
  rgb = Image(w, h, 3);
  const int bits = desc->comp[0].depth;
  // Grey (and grey with alpha) is replicated and rounded here, so that R = G = B exactly.
  const bool grey = desc->nb_components <= 2 && !(desc->flags & AV_PIX_FMT_FLAG_RGB) &&
                    !(desc->flags & AV_PIX_FMT_FLAG_PAL) && desc->log2_chroma_w == 0 &&
                    (pixels == AV_PIX_FMT_GRAY8 || (desc->comp[0].step == 2 && bits > 8));
  if (grey) {
    const bool big_endian = desc->flags & AV_PIX_FMT_FLAG_BE;
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* row = f.data[0] + std::ptrdiff_t(y) * f.linesize[0];
      for (int x = 0; x < w; ++x) {
        std::uint8_t v;
        if (bits == 8) {
          v = row[x];
        } else {
          const std::uint8_t* p = row + 2 * x;
          const unsigned word = big_endian ? (p[0] << 8 | p[1]) : (p[1] << 8 | p[0]);
          v = to_8_bits((word >> desc->comp[0].shift) & ((1u << bits) - 1), bits);
        }
        rgb.at(x, y, 0) = rgb.at(x, y, 1) = rgb.at(x, y, 2) = v;
      }
    }
    return Status::Ok();
  }
  const bool deep = bits > 8;
  const AVPixelFormat target = deep ? AV_PIX_FMT_RGB48 : AV_PIX_FMT_RGB24;
  if (!scale || scale_format != f.format) {
    scale.reset(sws_getContext(w, h, pixels, w, h, target,
                               SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr,
                               nullptr, nullptr));
    if (!scale) return fail(std::string("no conversion from ") + desc->name + " to RGB");
    scale_format = f.format;
    // The matrix and range the stream declares (BT.601 when it says nothing).
    const int space = f.colorspace == AVCOL_SPC_UNSPECIFIED ? SWS_CS_DEFAULT : f.colorspace;
    const bool full = f.color_range == AVCOL_RANGE_JPEG || pixels == AV_PIX_FMT_YUVJ420P ||
                      pixels == AV_PIX_FMT_YUVJ422P || pixels == AV_PIX_FMT_YUVJ444P;
    sws_setColorspaceDetails(scale.get(), sws_getCoefficients(space), full ? 1 : 0,
                             sws_getCoefficients(SWS_CS_DEFAULT), 1, 0, 1 << 16, 1 << 16);
  }
  const int row_bytes = w * (deep ? 6 : 3);
  converted.resize(std::size_t(row_bytes) * std::size_t(h));
  std::uint8_t* planes[4] = {converted.data(), nullptr, nullptr, nullptr};
  int strides[4] = {row_bytes, 0, 0, 0};
  if (sws_scale(scale.get(), f.data, f.linesize, 0, h, planes, strides) != h)
    return fail("converting the frame to RGB failed");
  if (!deep) {
    std::memcpy(rgb.data(), converted.data(), converted.size());
    return Status::Ok();
  }
  std::uint16_t word;
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    std::memcpy(&word, converted.data() + 2 * i, 2);  // RGB48 is native-endian
    rgb.data()[i] = to_8_bits(word, 16);
  }
  return Status::Ok();
}

Result<bool> VideoReader::read(Image& rgb, std::int64_t& ticks) {
  State& s = *state_;
  for (;;) {
    const int received = avcodec_receive_frame(s.codec.get(), s.frame.get());
    if (received == 0) {
      const AVFrame& f = *s.frame;
      if (f.width != width_ || f.height != height_) {
        const std::string size = std::to_string(f.width) + "x" + std::to_string(f.height);
        av_frame_unref(s.frame.get());
        return Status(ErrorCode::kSizeMismatch, s.path + ": frame " + std::to_string(s.decoded) +
                                                    " is " + size + ", not the stream's " +
                                                    std::to_string(width_) + "x" +
                                                    std::to_string(height_));
      }
      const std::int64_t pts = f.best_effort_timestamp;
      if (pts != AV_NOPTS_VALUE)
        ticks = av_rescale_q(pts, s.time_base, AVRational{1, 90000});
      else if (s.rate.num > 0)  // no time stamp: the frame's place at the stream's rate
        ticks = av_rescale_q(s.decoded, av_inv_q(s.rate), AVRational{1, 90000});
      else
        ticks = s.decoded * 3600;  // 25 frames/s
      const Status converted = s.convert(f, rgb);
      av_frame_unref(s.frame.get());
      if (!converted.ok()) return converted;
      ++s.decoded;
      return true;
    }
    if (received == AVERROR_EOF) return false;
    if (received != AVERROR(EAGAIN))
      return s.fail("the decoder failed (" + av_error_text(received) + ")");
    if (s.flushed) return false;
    const int read = av_read_frame(s.format.get(), s.packet.get());
    if (read == AVERROR_EOF) {
      s.flushed = true;
      avcodec_send_packet(s.codec.get(), nullptr);  // drain the frames it holds back
      continue;
    }
    if (read < 0) return s.fail("cannot read the file (" + av_error_text(read) + ")");
    if (s.packet->stream_index != s.stream) {
      av_packet_unref(s.packet.get());
      continue;
    }
    const int sent = avcodec_send_packet(s.codec.get(), s.packet.get());
    av_packet_unref(s.packet.get());
    if (sent < 0 && sent != AVERROR(EAGAIN))
      return s.fail("the decoder refused the data (" + av_error_text(sent) + ")");
  }
}

}  // namespace stereocast::enc_tool
