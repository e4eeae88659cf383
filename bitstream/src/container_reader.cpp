// ContainerReader: the elementary stream back out of MPEG-TS (our demultiplexer, over a file
// or a libavformat protocol), Matroska and MP4 (libavformat's demuxers), spec/containers.md §3–5.
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <deque>
#include <map>

#include "container_record.h"
#include "hevc.h"
#include "stereocast/container.h"
#include "ts_demux.h"

extern "C" {
#include <libavformat/avformat.h>
}

namespace stereocast {
namespace {

using namespace bitstream_internal;
using Clock = std::chrono::steady_clock;

std::string av_error_text(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

// A FILE* read through libavformat's I/O, the sniffed bytes first.
struct FileSource {
  std::FILE* file = nullptr;
  std::vector<std::uint8_t> head;
  std::size_t head_pos = 0;
  bool seekable = false;

  static int read(void* opaque, std::uint8_t* buf, int size) {
    auto* s = static_cast<FileSource*>(opaque);
    if (s->head_pos < s->head.size()) {
      const std::size_t n = std::min<std::size_t>(std::size_t(size), s->head.size() - s->head_pos);
      std::memcpy(buf, s->head.data() + s->head_pos, n);
      s->head_pos += n;
      return static_cast<int>(n);
    }
    const std::size_t got = std::fread(buf, 1, std::size_t(size), s->file);
    if (got == 0) return std::ferror(s->file) ? AVERROR(EIO) : AVERROR_EOF;
    return static_cast<int>(got);
  }
  static std::int64_t seek(void* opaque, std::int64_t offset, int whence) {
    auto* s = static_cast<FileSource*>(opaque);
    if (!s->seekable) return -1;
    if (whence == AVSEEK_SIZE) {
      struct stat st {};
      return fstat(fileno(s->file), &st) == 0 ? std::int64_t(st.st_size) : -1;
    }
    s->head_pos = s->head.size();  // the file itself from here on
    if (fseeko(s->file, offset, whence & ~AVSEEK_FORCE) != 0) return -1;
    return ftello(s->file);
  }
};

// Deadlines for blocking transport reads: libavformat polls this while it waits.
struct Deadline {
  Clock::time_point at = Clock::time_point::max();
  static int check(void* opaque) { return Clock::now() > static_cast<Deadline*>(opaque)->at; }
};

// The RTP payload of one datagram (RFC 3550: version 2, CSRCs, extension, padding).
std::span<const std::uint8_t> rtp_payload(std::span<const std::uint8_t> d) {
  if (d.size() < 12 || (d[0] >> 6) != 2) return {};
  std::size_t start = 12 + 4 * std::size_t(d[0] & 0x0F);
  if ((d[0] & 0x10) && d.size() >= start + 4)
    start += 4 + 4 * (std::size_t(d[start + 2]) << 8 | d[start + 3]);
  std::size_t end = d.size();
  if ((d[0] & 0x20) && end > 0) end -= std::min<std::size_t>(end, d[end - 1]);
  return start <= end ? d.subspan(start, end - start) : std::span<const std::uint8_t>{};
}

}  // namespace

std::uint64_t wall_clock_us() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

std::optional<TransportLog::Unit> TransportLog::find(std::uint64_t index) const {
  std::lock_guard lock(mutex);
  for (auto u = units.rbegin(); u != units.rend(); ++u)
    if (u->index == index) return *u;
  return std::nullopt;
}

struct ContainerReader::Impl {
  Container container = Container::kMpegTs;
  std::string name;
  std::shared_ptr<TransportLog> log = std::make_shared<TransportLog>();
  std::vector<std::uint8_t> out;  // elementary bytes ready
  std::size_t out_pos = 0;
  bool ended = false, any_record = false;

  // Sources: a file (FileSource, through libavformat for Matroska/MP4) or a URL.
  FileSource file;
  AVIOContext* io = nullptr;
  AVFormatContext* ic = nullptr;
  Deadline deadline;
  ContainerReadOptions options;
  bool url = false, rtp = false, any_byte = false;
  std::vector<std::uint8_t> buffer = std::vector<std::uint8_t>(1 << 16);

  // TS: our demultiplexer and the pairing of pictures with records by PTS.
  TsDemuxer ts;
  std::map<std::int64_t, TsPes> pictures;
  std::deque<std::pair<UnitRecord, std::int64_t>> waiting;

  // Matroska/MP4: the HEVC track and its NAL length size (0: Annex B).
  int video_stream = -1, length_size = 0;

  ~Impl() {
    if (ic) avformat_close_input(&ic);
    if (io && url) avio_closep(&io);
    if (io && !url) {
      av_freep(&io->buffer);
      avio_context_free(&io);
    }
  }

  void emit(const UnitRecord& r, std::int64_t pts,
            std::optional<std::span<const std::uint8_t>> picture) {
    const std::vector<std::uint8_t> bytes = restore_unit(r, picture);
    out.insert(out.end(), bytes.begin(), bytes.end());
    any_record = true;
    TransportLog::Unit u;
    u.index = r.index;
    u.pts = pts;
    u.random_access = r.random_access;
    u.sent_us = r.sent_us;
    u.received_us = wall_clock_us();
    u.picture_missing = r.elided && !(picture && picture->size() == r.elided_length);
    std::lock_guard lock(log->mutex);
    log->units.push_back(u);
  }

  // TS: the picture of `pts` rebuilt from its PES by the record's framing (the muxer may have
  // put an access unit delimiter before it: the last NAL units are the picture).
  std::optional<std::vector<std::uint8_t>> picture_for(const UnitRecord& r, const TsPes& pes) {
    if (pes.damaged || !pes.complete) return std::nullopt;
    const std::optional<AnnexB> split = split_annex_b(pes.data);
    const std::size_t k = r.framing.zeros_before.size();
    if (!split || split->nals.size() < k) return std::nullopt;
    return join_annex_b(std::span(split->nals).subspan(split->nals.size() - k), r.framing);
  }

  void resolve_waiting(bool at_end) {
    while (!waiting.empty()) {
      auto& [record, pts] = waiting.front();
      const auto found = pictures.find(pts);
      const bool later = !pictures.empty() && pictures.rbegin()->first > pts;
      if (found == pictures.end() && !later && !at_end) return;
      std::optional<std::vector<std::uint8_t>> picture;
      if (found != pictures.end()) picture = picture_for(record, found->second);
      emit(record, pts,
           picture ? std::optional(std::span<const std::uint8_t>(*picture)) : std::nullopt);
      for (auto p = pictures.begin(); p != pictures.end() && p->first <= pts;) {
        if (p->first < pts) ++log->pictures_lost;
        p = pictures.erase(p);
      }
      waiting.pop_front();
    }
  }

  void take_pes(TsPes pes) {
    if (pes.kind == TsPes::Kind::kVideo) {
      pictures[pes.pts] = std::move(pes);
      resolve_waiting(false);
      return;
    }
    if (pes.damaged) {
      ++log->records_lost;
      return;
    }
    Result<UnitRecord> record = read_unit_record(pes.data, !pes.complete);
    if (!record.ok()) {
      ++log->records_lost;
      return;
    }
    if (!record->elided) {
      emit(*record, pes.pts, std::nullopt);
      return;
    }
    waiting.emplace_back(std::move(record).value(), pes.pts);
    resolve_waiting(false);
  }

  // Raw bytes from the file or the transport; 0 at the end.
  Result<std::size_t> raw(std::span<std::uint8_t> into) {
    if (!url) {
      const int got = FileSource::read(&file, into.data(), static_cast<int>(into.size()));
      if (got == AVERROR_EOF) return std::size_t{0};
      if (got < 0) return Status(ErrorCode::kIoError, name + ": read failed");
      return std::size_t(got);
    }
    deadline.at =
        Clock::now() + std::chrono::milliseconds(static_cast<std::int64_t>(
                           1000 * (any_byte ? options.idle_seconds : options.wait_seconds)));
    const int got = avio_read_partial(io, into.data(), static_cast<int>(into.size()));
    if (got == AVERROR_EXIT || (got == AVERROR_EOF && !any_byte) || got == AVERROR(ETIMEDOUT)) {
      if (!any_byte)
        return Status(ErrorCode::kIoError, name + ": nothing received in " +
                                               std::to_string(int(options.wait_seconds)) +
                                               " s (is the sender running?)");
      log->notes.push_back(name + ": nothing received for " +
                           std::to_string(int(options.idle_seconds)) +
                           " s: the programme has ended");
      return std::size_t{0};
    }
    if (got == AVERROR_EOF) return std::size_t{0};
    if (got < 0 && any_byte) {
      // A connection the sender closed (SRT) ends the programme as silence does.
      log->notes.push_back(name + ": the sender closed the connection (" + av_error_text(got) +
                           "): the programme has ended");
      return std::size_t{0};
    }
    if (got < 0) return Status(ErrorCode::kIoError, name + ": " + av_error_text(got));
    any_byte = true;
    return std::size_t(got);
  }

  Status pump_ts() {
    STEREOCAST_ASSIGN_OR_RETURN(const std::size_t got, raw(buffer));
    if (got == 0) {
      ts.close();
      if (ts.cut_packet_bytes() > 0)
        log->notes.push_back(name + ": cut inside a TS packet (its last " +
                             std::to_string(ts.cut_packet_bytes()) +
                             " bytes of 188): the unit in progress is lost or truncated");
    } else {
      std::span<const std::uint8_t> bytes(buffer.data(), got);
      if (rtp) bytes = rtp_payload(bytes);
      ts.push(bytes);
    }
    while (std::optional<TsPes> pes = ts.next()) take_pes(std::move(*pes));
    log->continuity_errors = ts.continuity_errors();
    log->resync_bytes = ts.skipped_bytes();
    if (got == 0) {
      resolve_waiting(true);
      ended = true;
    }
    if (!any_record && (got == 0 || ts.bytes_in() > (std::uint64_t{8} << 20))) {
      if (!ts.saw_programme())
        return {ErrorCode::kUnsupportedFormat,
                name + ": an MPEG-TS without a programme (no PAT and PMT)"};
      if (!ts.saw_data_stream())
        return {ErrorCode::kUnsupportedFormat,
                name +
                    ": an MPEG-TS without stereocast data (no private data stream): an "
                    "ordinary programme, not a stereocast one"};
      if (got == 0 || log->records_lost == 0)
        return {ErrorCode::kUnsupportedFormat,
                name + ": an MPEG-TS whose private data is not stereocast's"};
    }
    return {};
  }

  Status open_matroska_or_mp4() {
    quiet_codec_logs();
    auto* io_buffer = static_cast<std::uint8_t*>(av_malloc(1 << 16));
    io = avio_alloc_context(io_buffer, 1 << 16, 0, &file, &FileSource::read, nullptr,
                            file.seekable ? &FileSource::seek : nullptr);
    ic = avformat_alloc_context();
    if (!io || !ic) return {ErrorCode::kLimitExceeded, "out of memory"};
    ic->pb = io;
    const AVInputFormat* format =
        av_find_input_format(container == Container::kMp4 ? "mov" : "matroska");
    if (const int opened = avformat_open_input(&ic, name.c_str(), format, nullptr); opened < 0) {
      ic = nullptr;
      return {ErrorCode::kUnsupportedFormat, name + ": not a readable " +
                                                 std::string(container_name(container)) +
                                                 " file: " + av_error_text(opened)};
    }
    for (unsigned i = 0; i < ic->nb_streams; ++i) {
      const AVCodecParameters* par = ic->streams[i]->codecpar;
      if (par->codec_id != AV_CODEC_ID_HEVC) continue;
      video_stream = static_cast<int>(i);
      if (par->extradata_size >= 23 && par->extradata[0] == 1)
        length_size = (par->extradata[21] & 3) + 1;
    }
    if (video_stream < 0)
      return {ErrorCode::kUnsupportedFormat,
              name + ": no HEVC track, so no stereocast data (spec/containers.md §4)"};
    return {};
  }

  Status pump_matroska_or_mp4() {
    AVPacket* pkt = av_packet_alloc();
    if (!pkt) return {ErrorCode::kLimitExceeded, "out of memory"};
    const int got = av_read_frame(ic, pkt);
    Status status;
    if (got < 0) {
      ended = true;
      if (got != AVERROR_EOF) status = {ErrorCode::kIoError, name + ": " + av_error_text(got)};
    } else if (pkt->stream_index == video_stream) {
      status = take_access_unit({pkt->data, std::size_t(pkt->size)}, pkt->pts);
    }
    av_packet_free(&pkt);
    if (status.ok() && ended && !any_record)
      status = {ErrorCode::kUnsupportedFormat, name + ": its HEVC track carries no stereocast SEI"};
    return status;
  }

  Status take_access_unit(std::span<const std::uint8_t> data, std::int64_t pts) {
    std::vector<std::span<const std::uint8_t>> nals;
    if (length_size > 0) {
      if (auto split = split_length_prefixed(data, length_size)) nals = std::move(*split);
    } else if (auto split = split_annex_b(data)) {
      nals = std::move(split->nals);
    }
    std::optional<std::vector<std::uint8_t>> payload;
    std::size_t sei = nals.size();
    while (sei > 0 && !(payload = stereocast_sei_payload(nals[sei - 1]))) --sei;
    if (!payload) {
      if (!any_record)
        return {ErrorCode::kUnsupportedFormat,
                name +
                    ": an HEVC track without stereocast data (no stereocast SEI in its "
                    "pictures): an ordinary video, not a stereocast programme"};
      ++log->records_lost;
      return {};
    }
    Result<UnitRecord> record = read_unit_record(*payload, false);
    if (!record.ok()) {
      ++log->records_lost;
      return {};
    }
    const std::size_t k = record->framing.zeros_before.size();
    std::optional<std::vector<std::uint8_t>> picture;
    if (record->elided && sei - 1 >= k)
      picture = join_annex_b(std::span(nals).subspan(sei - 1 - k, k), record->framing);
    emit(*record, pts,
         picture ? std::optional(std::span<const std::uint8_t>(*picture)) : std::nullopt);
    return {};
  }
};

Result<ContainerReader> ContainerReader::open_file(std::FILE* f, bool seekable,
                                                   std::vector<std::uint8_t> head,
                                                   Container container, const std::string& name) {
  ContainerReader r;
  r.impl_ = std::make_unique<Impl>();
  Impl& s = *r.impl_;
  s.container = container;
  s.name = name;
  s.file.file = f;
  s.file.head = std::move(head);
  s.file.seekable = seekable;
  if (container == Container::kMatroska || container == Container::kMp4)
    STEREOCAST_RETURN_IF_ERROR(s.open_matroska_or_mp4());
  return r;
}

Result<ContainerReader> ContainerReader::open_url(const std::string& url,
                                                  const ContainerReadOptions& options) {
  ContainerReader r;
  r.impl_ = std::make_unique<Impl>();
  Impl& s = *r.impl_;
  s.name = url;
  s.url = true;
  s.rtp = url.rfind("rtp://", 0) == 0;
  s.options = options;
  quiet_codec_logs();
  avformat_network_init();
  AVDictionary* opts = nullptr;
  // A deep socket buffer and a receive thread (libavformat's FIFO) ride out a decoder that is
  // briefly slower than the stream; an overrun then costs packets, not the connection.
  av_dict_set(&opts, "buffer_size", "8388608", 0);
  av_dict_set(&opts, "fifo_size", "200000", 0);
  av_dict_set(&opts, "overrun_nonfatal", "1", 0);
  const AVIOInterruptCB interrupt{&Deadline::check, &s.deadline};
  s.deadline.at = Clock::now() +
                  std::chrono::milliseconds(static_cast<std::int64_t>(1000 * options.wait_seconds));
  const int opened = avio_open2(&s.io, url.c_str(), AVIO_FLAG_READ, &interrupt, &opts);
  av_dict_free(&opts);
  if (opened < 0)
    return Status(ErrorCode::kIoError, url + ": cannot open: " + av_error_text(opened));
  return r;
}

ContainerReader::ContainerReader(ContainerReader&&) noexcept = default;
ContainerReader& ContainerReader::operator=(ContainerReader&&) noexcept = default;
ContainerReader::~ContainerReader() = default;

Result<std::size_t> ContainerReader::read(std::span<std::uint8_t> into) {
  Impl& s = *impl_;
  while (s.out_pos == s.out.size() && !s.ended) {
    s.out.clear();
    s.out_pos = 0;
    STEREOCAST_RETURN_IF_ERROR(s.container == Container::kMpegTs ? s.pump_ts()
                                                                 : s.pump_matroska_or_mp4());
  }
  const std::size_t n = std::min(into.size(), s.out.size() - s.out_pos);
  std::memcpy(into.data(), s.out.data() + s.out_pos, n);
  s.out_pos += n;
  return n;
}

bool ContainerReader::at_end() const { return impl_->ended && impl_->out_pos == impl_->out.size(); }
std::shared_ptr<const TransportLog> ContainerReader::log() const { return impl_->log; }

std::string_view container_name(Container c) {
  switch (c) {
    case Container::kScast:
      return "scast";
    case Container::kMpegTs:
      return "ts";
    case Container::kMatroska:
      return "mkv";
    case Container::kMp4:
      return "mp4";
  }
  return "?";
}

std::optional<Container> parse_container(std::string_view name) {
  for (const Container c :
       {Container::kScast, Container::kMpegTs, Container::kMatroska, Container::kMp4})
    if (container_name(c) == name) return c;
  return std::nullopt;
}

bool is_url(const std::string& path) {
  const std::size_t colon = path.find("://");
  return colon != std::string::npos && colon > 0 &&
         std::all_of(path.begin(), path.begin() + std::ptrdiff_t(colon),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)); });
}

Result<Container> container_for_path(const std::string& path) {
  if (is_url(path)) return Container::kMpegTs;
  const std::size_t dot = path.rfind('.');
  std::string ext = dot == std::string::npos || path.find('/', dot) != std::string::npos
                        ? ""
                        : path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "scast") return Container::kScast;
  if (ext == "ts" || ext == "m2ts") return Container::kMpegTs;
  if (ext == "mkv") return Container::kMatroska;
  if (ext == "mp4") return Container::kMp4;
  return Status(ErrorCode::kInvalidArgument,
                "'" + path +
                    "': name a .scast, .ts, .mkv or .mp4 file (or a udp://, rtp://, "
                    "srt:// URL), or give --container");
}

std::optional<Container> sniff_container(std::span<const std::uint8_t> h) {
  static constexpr std::uint8_t kSignature[8] = {0x8A, 'S', 'C', 'A', 'S', 'T', '\r', '\n'};
  if (h.size() >= 8 && std::memcmp(h.data(), kSignature, 8) == 0) return Container::kScast;
  if (h.size() >= 4 && h[0] == 0x1A && h[1] == 0x45 && h[2] == 0xDF && h[3] == 0xA3)
    return Container::kMatroska;
  if (h.size() >= 8 && std::memcmp(h.data() + 4, "ftyp", 4) == 0) return Container::kMp4;
  if (h.size() >= kTsPacketSize) {
    for (std::size_t i = 0; i < h.size(); i += kTsPacketSize)
      if (h[i] != 0x47) return std::nullopt;
    return Container::kMpegTs;
  }
  return std::nullopt;
}

}  // namespace stereocast
