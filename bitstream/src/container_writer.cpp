// ContainerWriter: the elementary stream's units into MPEG-TS, Matroska or MP4 through
// libavformat (spec/containers.md §3–4), and for live output paced from a thread of its own.
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <fstream>
#include <mutex>
#include <thread>

#include "container_record.h"
#include "elementary_units.h"
#include "hevc.h"
#include "hevc_track.h"
#include "stereocast/container.h"

extern "C" {
#include <libavformat/avformat.h>
}

namespace stereocast {
namespace {

using namespace bitstream_internal;

std::string av_error_text(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

// The record of a unit (spec/containers.md §2), its base picture elided when it has one whose
// Annex B framing rebuilds it exactly (else it travels whole in the record as well).
UnitRecord record_of(const ElementaryUnit& u, bool with_picture) {
  UnitRecord r;
  r.random_access = u.random_access;
  r.index = u.index;
  r.sent_us = wall_clock_us();
  r.bytes = u.bytes;
  if (!with_picture) return r;
  const std::span<const std::uint8_t> picture =
      std::span<const std::uint8_t>(u.bytes).subspan(u.picture_offset, u.picture_length);
  const std::optional<AnnexB> split = split_annex_b(picture);
  if (!split || join_annex_b(split->nals, split->framing) !=
                    std::vector<std::uint8_t>(picture.begin(), picture.end()))
    return r;
  r.elided = true;
  r.elided_offset = static_cast<std::uint32_t>(u.picture_offset);
  r.elided_length = static_cast<std::uint32_t>(u.picture_length);
  r.framing = split->framing;
  r.bytes.erase(r.bytes.begin() + std::ptrdiff_t(u.picture_offset),
                r.bytes.begin() + std::ptrdiff_t(u.picture_offset + u.picture_length));
  return r;
}

const char* format_for(Container c, const std::string& target) {
  if (c == Container::kMatroska) return "matroska";
  if (c == Container::kMp4) return "mp4";
  return target.rfind("rtp://", 0) == 0 ? "rtp_mpegts" : "mpegts";
}

}  // namespace

struct ContainerWriter::Impl {
  Container container = Container::kMpegTs;
  std::string target;
  ContainerWriterOptions options;
  ElementarySplitter splitter;
  AVFormatContext* oc = nullptr;
  AVStream *video = nullptr, *data = nullptr;
  AVRational time_base{1, 90000};
  bool header = false, finished = false;
  std::uint64_t units = 0;
  std::optional<ElementaryUnit> held;  // files: one unit back, to know its duration
  std::int64_t last_duration = 1;
  std::ofstream send_log;

  // Live: units wait here for their time; the thread sends them.
  std::thread sender;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<ElementaryUnit> queue;
  bool closing = false;
  Status send_status;

  ~Impl() {
    stop_sender();
    if (oc) {
      if (oc->pb && !(oc->oformat->flags & AVFMT_NOFILE)) avio_closep(&oc->pb);
      avformat_free_context(oc);
    }
  }

  Status open_output() {
    quiet_codec_logs();
    const bool url = is_url(target);
    const std::string where = target == "-" ? "pipe:1" : target;
    if (avformat_alloc_output_context2(&oc, nullptr, format_for(container, target), where.c_str()) <
            0 ||
        !oc)
      return {ErrorCode::kUnsupportedFormat, "this FFmpeg cannot write " + target};
    AVDictionary* io = nullptr;
    // Seven TS packets a datagram, the size every UDP and SRT receiver expects.
    if (url && target.find("pkt_size") == std::string::npos)
      av_dict_set(&io, "pkt_size", "1316", 0);
    const int opened = avio_open2(&oc->pb, where.c_str(), AVIO_FLAG_WRITE, nullptr, &io);
    av_dict_free(&io);
    if (opened < 0)
      return {ErrorCode::kIoError, target + ": cannot open for writing: " + av_error_text(opened)};
    if (!options.send_log.empty()) {
      send_log.open(options.send_log);
      if (!send_log) return {ErrorCode::kIoError, options.send_log + ": cannot open for writing"};
      send_log << "index,pts,random_access,sent_us\n";
    }
    return {};
  }

  Status write_header(const ElementaryUnit& first) {
    const int profile = splitter.profile().value_or(0);
    if (profile != 1 && container != Container::kMpegTs)
      return {ErrorCode::kUnsupportedFormat,
              "an intra-profile stream has no HEVC base view to carry it in " +
                  std::string(container_name(container)) + ": use MPEG-TS (.ts)"};
    const TimeBase tb = splitter.time_base();
    time_base = {static_cast<int>(tb.numerator), static_cast<int>(tb.denominator)};
    if (profile == 1) {
      video = avformat_new_stream(oc, nullptr);
      if (!video) return {ErrorCode::kLimitExceeded, "out of memory"};
      video->time_base = time_base;
      const PictureFormat f = texture_picture_format(first.width, first.height);
      STEREOCAST_RETURN_IF_ERROR(
          describe_base_view_track(video->codecpar, f.width, f.height,
                                   std::span<const std::uint8_t>(first.bytes)
                                       .subspan(first.picture_offset, first.picture_length)));
    }
    if (container == Container::kMpegTs) {
      data = avformat_new_stream(oc, nullptr);
      if (!data) return {ErrorCode::kLimitExceeded, "out of memory"};
      data->time_base = time_base;
      data->codecpar->codec_type = AVMEDIA_TYPE_DATA;
      data->codecpar->codec_id = AV_CODEC_ID_BIN_DATA;
    }
    AVDictionary* opts = nullptr;
    // A bounded video PES ends where its length says, so a receiver has the picture without
    // waiting for the next one (spec/containers.md §3.2).
    if (container == Container::kMpegTs) av_dict_set(&opts, "omit_video_pes_length", "0", 0);
    const int written = avformat_write_header(oc, &opts);
    av_dict_free(&opts);
    if (written < 0)
      return {ErrorCode::kIoError,
              target + ": cannot write the container header: " + av_error_text(written)};
    header = true;
    return {};
  }

  Status packet(AVStream* st, std::span<const std::uint8_t> bytes, std::int64_t ts,
                std::int64_t duration, bool key) {
    AVPacket* pkt = av_packet_alloc();
    if (!pkt || av_new_packet(pkt, static_cast<int>(bytes.size())) < 0) {
      av_packet_free(&pkt);
      return {ErrorCode::kLimitExceeded, "out of memory"};
    }
    std::memcpy(pkt->data, bytes.data(), bytes.size());
    pkt->pts = pkt->dts = ts;  // no reordering: decode order is presentation order
    pkt->duration = duration;
    av_packet_rescale_ts(pkt, time_base, st->time_base);
    pkt->stream_index = st->index;
    if (key) pkt->flags |= AV_PKT_FLAG_KEY;
    const int written = av_write_frame(oc, pkt);
    av_packet_free(&pkt);
    if (written < 0)
      return {ErrorCode::kIoError, target + ": cannot write: " + av_error_text(written)};
    return {};
  }

  Status mux(const ElementaryUnit& u, std::int64_t duration) {
    const UnitRecord record = record_of(u, video != nullptr);
    const std::vector<std::uint8_t> bytes = write_unit_record(record);
    const std::span<const std::uint8_t> picture =
        std::span<const std::uint8_t>(u.bytes).subspan(u.picture_offset, u.picture_length);
    if (container == Container::kMpegTs) {
      // The picture first: a receiver then has it when the record, which needs it, arrives.
      if (video)
        STEREOCAST_RETURN_IF_ERROR(packet(video, picture, u.timestamp, duration, u.random_access));
      STEREOCAST_RETURN_IF_ERROR(packet(data, bytes, u.timestamp, duration, u.random_access));
    } else {
      std::vector<std::uint8_t> au(picture.begin(), picture.end());
      au.insert(au.end(), {0, 0, 1});
      const std::vector<std::uint8_t> sei = stereocast_sei_nal(bytes);
      au.insert(au.end(), sei.begin(), sei.end());
      STEREOCAST_RETURN_IF_ERROR(packet(video, au, u.timestamp, duration, u.random_access));
    }
    if (options.live) avio_flush(oc->pb);
    if (send_log.is_open())
      send_log << u.index << ',' << av_rescale_q(u.timestamp, time_base, {1, 90000}) << ','
               << (u.random_access ? 1 : 0) << ',' << record.sent_us << '\n';
    ++units;
    return {};
  }

  // Live: each unit at its presentation time after the first's departure.
  void send_loop() {
    std::optional<std::chrono::steady_clock::time_point> start;
    std::int64_t first_ts = 0;
    while (true) {
      ElementaryUnit u;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return closing || !queue.empty(); });
        if (queue.empty()) return;
        u = std::move(queue.front());
        queue.pop_front();
      }
      if (!start) {
        start = std::chrono::steady_clock::now();
        first_ts = u.timestamp;
      }
      const double seconds = double(u.timestamp - first_ts) * time_base.num / time_base.den;
      std::this_thread::sleep_until(
          *start + std::chrono::microseconds(static_cast<std::int64_t>(seconds * 1e6)));
      const Status sent = mux(u, last_duration);
      std::lock_guard lock(mutex);
      if (!sent.ok() && send_status.ok()) send_status = sent;
    }
  }

  void stop_sender() {
    if (!sender.joinable()) return;
    {
      std::lock_guard lock(mutex);
      closing = true;
    }
    changed.notify_all();
    sender.join();
  }

  Status take(ElementaryUnit u) {
    if (!header) {
      STEREOCAST_RETURN_IF_ERROR(write_header(u));
      if (options.live) sender = std::thread([this] { send_loop(); });
    }
    if (options.live) {
      std::lock_guard lock(mutex);
      STEREOCAST_RETURN_IF_ERROR(send_status);
      queue.push_back(std::move(u));
      changed.notify_all();
      return {};
    }
    if (held) {
      last_duration = std::max<std::int64_t>(1, u.timestamp - held->timestamp);
      STEREOCAST_RETURN_IF_ERROR(mux(*held, last_duration));
    }
    held = std::move(u);
    return {};
  }
};

Result<ContainerWriter> ContainerWriter::open(const std::string& target, Container container,
                                              ContainerWriterOptions options) {
  if (container == Container::kScast)
    return Status(ErrorCode::kInvalidArgument, "a .scast file needs no container writer");
  if (is_url(target) && container != Container::kMpegTs)
    return Status(ErrorCode::kInvalidArgument, target + ": live transports carry MPEG-TS");
  ContainerWriter w;
  w.impl_ = std::make_unique<Impl>();
  w.impl_->container = container;
  w.impl_->target = target;
  w.impl_->options = std::move(options);
  STEREOCAST_RETURN_IF_ERROR(w.impl_->open_output());
  return w;
}

ContainerWriter::ContainerWriter(ContainerWriter&&) noexcept = default;
ContainerWriter& ContainerWriter::operator=(ContainerWriter&&) noexcept = default;
ContainerWriter::~ContainerWriter() = default;

Status ContainerWriter::write(std::span<const std::uint8_t> bytes) {
  Impl& s = *impl_;
  s.splitter.push(bytes);
  while (true) {
    STEREOCAST_ASSIGN_OR_RETURN(std::optional<ElementaryUnit> unit, s.splitter.next());
    if (!unit) return {};
    STEREOCAST_RETURN_IF_ERROR(s.take(std::move(*unit)));
  }
}

Status ContainerWriter::finish() {
  Impl& s = *impl_;
  if (s.finished) return {};
  s.finished = true;
  STEREOCAST_RETURN_IF_ERROR(s.splitter.finish());
  s.stop_sender();
  STEREOCAST_RETURN_IF_ERROR(s.send_status);
  if (s.held) STEREOCAST_RETURN_IF_ERROR(s.mux(*s.held, s.last_duration));
  s.held.reset();
  if (!s.header)
    return {ErrorCode::kCorruptStream, "the stream holds no unit: nothing to mux into " + s.target};
  if (const int done = av_write_trailer(s.oc); done < 0)
    return {ErrorCode::kIoError, s.target + ": cannot finish: " + av_error_text(done)};
  if (s.oc->pb && !(s.oc->oformat->flags & AVFMT_NOFILE)) {
    avio_flush(s.oc->pb);
    // A transport may still hold the last units (SRT's latency window): let them leave
    // before the connection closes.
    if (s.options.live) std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    if (s.oc->pb->error < 0)
      return {ErrorCode::kIoError, s.target + ": write failed: " + av_error_text(s.oc->pb->error)};
    avio_closep(&s.oc->pb);
  }
  return {};
}

std::uint64_t ContainerWriter::units() const { return impl_->units; }

}  // namespace stereocast
