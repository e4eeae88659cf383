// A stereocast stream inside ordinary containers and live transports (spec/containers.md):
// MPEG-TS (files and udp://, rtp://, srt:// through libavformat's protocols), Matroska and
// MP4. The base view is an ordinary HEVC video track; the rest of each unit rides as private
// data (TS) or inside the base view's access units as SEI messages (Matroska, MP4). Reading
// gives back the elementary stream, byte for byte.
//
// Readers are used through StreamFile (stream_file.h), which sniffs its input; the writer is
// used by stereocast-enc and stereocast-mux.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "stereocast/status.h"

namespace stereocast {

enum class Container { kScast, kMpegTs, kMatroska, kMp4 };
std::string_view container_name(Container c);  // "scast", "ts", "mkv", "mp4"
// By name: "scast", "ts", "mkv", "mp4"; nothing otherwise.
std::optional<Container> parse_container(std::string_view name);
// A URL (scheme://...): live transports carry MPEG-TS.
bool is_url(const std::string& path);
// A path's container by its extension (.scast, .ts/.m2ts, .mkv, .mp4; a URL is TS), or
// kInvalidArgument naming the path.
Result<Container> container_for_path(const std::string& path);
// What the first bytes are (spec/containers.md §1): the .scast signature, a TS sync byte every
// 188 bytes, an EBML header, an MP4 'ftyp' box. Needs up to kSniffBytes bytes (fewer when
// the input is shorter); nothing when they are none of these.
inline constexpr std::size_t kSniffBytes = 3 * 188 + 1;
std::optional<Container> sniff_container(std::span<const std::uint8_t> head);

struct ContainerWriterOptions {
  // Live output: each unit leaves at its presentation time (after the first, paced from a
  // thread of the writer's, so the encoder may run ahead) and is flushed to the transport at
  // once. For URLs.
  bool live = false;
  // Informative log of every unit sent, one CSV line each: index,pts,random_access,sent_us
  // (the 90 kHz TS timestamp and the sender's wall clock in µs since 1970); empty = none.
  std::string send_log;
};

// Muxes an elementary stream given in pieces of any size (StreamWriter::take's). One stream
// (a second signature is kUnsupportedInput); an intra-profile stream only into TS.
class ContainerWriter {
 public:
  // `target` a file path ("-" = standard output) or a URL (udp://, rtp://, srt://: TS).
  static Result<ContainerWriter> open(const std::string& target, Container container,
                                      ContainerWriterOptions options = {});
  ContainerWriter(ContainerWriter&&) noexcept;
  ContainerWriter& operator=(ContainerWriter&&) noexcept;
  ~ContainerWriter();

  // kCorruptStream for bytes that are not a valid stream's, kUnsupportedFormat for an
  // intra stream into Matroska or MP4, kIoError when the output fails (naming it).
  Status write(std::span<const std::uint8_t> bytes);
  // The stream has ended: every unit written (live: sent), the container closed.
  Status finish();
  std::uint64_t units() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ContainerWriter() = default;
};

// What a receiver learns from the transport, beside the stream: per unit, the sender's and
// its own wall clock (latency), and the damage it saw. Filled as the reader reads.
struct TransportLog {
  struct Unit {
    std::uint64_t index = 0;  // the record's (informative) unit index
    std::int64_t pts = -1;    // 90 kHz (TS), or the track's timestamp in its time base
    bool random_access = false;
    std::uint64_t sent_us = 0;  // sender's wall clock at output (0 unknown)
    std::uint64_t received_us = 0;
    bool picture_missing = false;  // base picture lost or damaged: the unit will not decode
  };
  std::vector<Unit> units;          // in arrival order
  std::uint64_t records_lost = 0;   // unit records damaged in transport (dropped)
  std::uint64_t pictures_lost = 0;  // base pictures without their record (dropped)
  std::uint64_t continuity_errors = 0;
  std::uint64_t resync_bytes = 0;  // bytes skipped to regain TS packet sync
  std::vector<std::string> notes;  // for people: a cut file, a timeout, ...
  // The unit whose record index is `index` (the last such), if any: a copy, since the reader
  // may be adding units on another thread (it holds `mutex` while it adds).
  std::optional<Unit> find(std::uint64_t index) const;
  mutable std::mutex mutex;
};

struct ContainerReadOptions {
  double wait_seconds = 30;  // URLs: for the first byte (the sender may start later)
  double idle_seconds = 5;   // URLs: without data after the first: the programme has ended
};

// The elementary stream out of a container or transport. Opened by StreamFile, which has read
// `head` (the sniffed bytes) from `file` already; a URL is opened by libavformat.
class ContainerReader {
 public:
  static Result<ContainerReader> open_file(std::FILE* file, bool seekable,
                                           std::vector<std::uint8_t> head, Container container,
                                           const std::string& name);
  static Result<ContainerReader> open_url(const std::string& url,
                                          const ContainerReadOptions& options);
  ContainerReader(ContainerReader&&) noexcept;
  ContainerReader& operator=(ContainerReader&&) noexcept;
  ~ContainerReader();

  // Up to buffer.size() bytes of the elementary stream; 0 at its end. kUnsupportedFormat for a
  // container without stereocast data, kIoError for a transport that fails or a first byte
  // that does not come within wait_seconds.
  Result<std::size_t> read(std::span<std::uint8_t> buffer);
  bool at_end() const;
  std::shared_ptr<const TransportLog> log() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ContainerReader() = default;
};

// One MPEG-TS packet's PID and, when a PES packet starts in it, its PTS (90 kHz): what a relay
// logs of the packets it drops. Nothing for a packet that is not 188 bytes starting 0x47.
struct TsPacketInfo {
  int pid = -1;
  bool unit_start = false;
  std::optional<std::int64_t> pts;
};
std::optional<TsPacketInfo> ts_packet_info(std::span<const std::uint8_t> packet);

// A whole file or URL's elementary stream (whatever its container) in memory.
Result<std::vector<std::uint8_t>> read_programme_bytes(const std::string& path);

// The wall clock in µs since 1970 (what records carry, spec/containers.md §2).
std::uint64_t wall_clock_us();

}  // namespace stereocast
