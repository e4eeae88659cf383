// The base view: view 0's TXTR data, collected from the decoded units, and written as a raw
// HEVC elementary stream or muxed by libavformat.
#include "stereocast/base_view.h"

#include <cstring>
#include <fstream>

#include "hevc.h"
#include "hevc_track.h"
#include "stereocast/bitstream.h"

extern "C" {
#include <libavformat/avformat.h>
}

namespace stereocast {

Result<BaseView> base_view_of(std::span<const std::uint8_t> bytes) {
  StreamReader reader;
  reader.push(bytes);
  reader.close();
  BaseView out;
  std::optional<std::uint64_t> stream;
  while (std::optional<DecodedUnit> u = reader.next()) {
    if (!stream) {
      if (reader.header()->profile != kProfileVideo)
        return Status{ErrorCode::kUnsupportedFormat,
                      "not a video-profile stream (profile " +
                          std::to_string(reader.header()->profile) +
                          "): an intra stream has no ordinary base view"};
      stream = u->info.stream;
      out.time_base = reader.header()->time_base;
    }
    if (u->info.stream != *stream) break;
    for (const ChunkInfo& c : u->info.chunks) {
      if (c.type != "TXTR") continue;
      // The chunk's payload starts 8 bytes in; the coded picture 4 bytes into the payload.
      const std::size_t begin = c.offset + 12, end = c.offset + 8 + c.length;
      BaseViewPicture p;
      p.data.assign(bytes.begin() + static_cast<std::ptrdiff_t>(begin),
                    bytes.begin() + static_cast<std::ptrdiff_t>(end));
      p.timestamp = u->unit.timestamp;
      p.random_access = u->info.random_access;
      out.pictures.push_back(std::move(p));
      break;  // view 0's is the first
    }
    if (out.width == 0) {
      const bitstream_internal::PictureFormat f = bitstream_internal::texture_picture_format(
          u->unit.views[0].view.width(), u->unit.views[0].view.height());
      out.width = f.width;
      out.height = f.height;
    }
  }
  if (out.pictures.empty())
    return Status{ErrorCode::kCorruptStream,
                  reader.errors().empty() ? "the stream holds no access unit"
                                          : "no unit decodes: " + reader.errors().front().message};
  return out;
}

namespace {

std::string extension_of(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return "";
  std::string e = path.substr(dot + 1);
  for (char& ch : e) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return e;
}

Status write_raw(const BaseView& view, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  for (const BaseViewPicture& p : view.pictures)
    f.write(reinterpret_cast<const char*>(p.data.data()),
            static_cast<std::streamsize>(p.data.size()));
  f.close();
  if (!f) return {ErrorCode::kIoError, "cannot write " + path};
  return {};
}

Status mux(const BaseView& view, const std::string& path, const char* format) {
  bitstream_internal::quiet_codec_logs();
  AVFormatContext* oc = nullptr;
  if (avformat_alloc_output_context2(&oc, nullptr, format, path.c_str()) < 0 || !oc)
    return {ErrorCode::kUnsupportedFormat, "this FFmpeg cannot write " + std::string(format)};
  struct Closer {
    AVFormatContext* oc;
    ~Closer() {
      if (oc->pb) avio_closep(&oc->pb);
      avformat_free_context(oc);
    }
  } closer{oc};
  AVStream* st = avformat_new_stream(oc, nullptr);
  if (!st) return {ErrorCode::kLimitExceeded, "out of memory"};
  const AVRational time_base{static_cast<int>(view.time_base.numerator),
                             static_cast<int>(view.time_base.denominator)};
  st->time_base = time_base;
  STEREOCAST_RETURN_IF_ERROR(bitstream_internal::describe_base_view_track(
      st->codecpar, view.width, view.height, view.pictures.front().data));
  if (avio_open(&oc->pb, path.c_str(), AVIO_FLAG_WRITE) < 0)
    return {ErrorCode::kIoError, "cannot open " + path + " for writing"};
  if (avformat_write_header(oc, nullptr) < 0)
    return {ErrorCode::kIoError, "cannot write the " + std::string(format) + " header of " + path};
  AVPacket* pkt = av_packet_alloc();
  if (!pkt) return {ErrorCode::kLimitExceeded, "out of memory"};
  Status status;
  for (std::size_t i = 0; i < view.pictures.size(); ++i) {
    const BaseViewPicture& p = view.pictures[i];
    if (av_new_packet(pkt, static_cast<int>(p.data.size())) < 0) {
      status = {ErrorCode::kLimitExceeded, "out of memory"};
      break;
    }
    std::memcpy(pkt->data, p.data.data(), p.data.size());
    pkt->pts = pkt->dts = p.timestamp;  // no reordering: decode order is presentation order
    // MP4 gives every sample a duration (the last one's would be 0, and dropped on reading).
    const std::size_t next = i + 1 < view.pictures.size() ? i + 1 : i;
    const std::size_t prev = next == i ? (i > 0 ? i - 1 : i) : i;
    pkt->duration = view.pictures[next].timestamp - view.pictures[prev].timestamp;
    av_packet_rescale_ts(pkt, time_base, st->time_base);
    pkt->stream_index = st->index;
    if (p.random_access) pkt->flags |= AV_PKT_FLAG_KEY;
    if (av_interleaved_write_frame(oc, pkt) < 0) {
      status = {ErrorCode::kIoError, "cannot write a picture to " + path};
      break;
    }
  }
  av_packet_free(&pkt);
  if (av_write_trailer(oc) < 0 && status.ok())
    status = {ErrorCode::kIoError, "cannot finish " + path};
  return status;
}

}  // namespace

Status write_base_view(const BaseView& view, const std::string& path) {
  if (view.pictures.empty()) return {ErrorCode::kInvalidArgument, "a base view without pictures"};
  const std::string ext = extension_of(path);
  if (ext == "hevc" || ext == "h265" || ext == "265") return write_raw(view, path);
  if (ext == "mkv") return mux(view, path, "matroska");
  if (ext == "mp4") return mux(view, path, "mp4");
  if (ext == "ts") return mux(view, path, "mpegts");
  return {ErrorCode::kInvalidArgument,
          "the base view goes to .hevc (.h265, .265), .mkv, .mp4 or .ts, not '" + path + "'"};
}

}  // namespace stereocast
