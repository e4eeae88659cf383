// A transport-stream demultiplexer of our own (spec/containers.md §3.3): libavformat's holds a
// private-data stream back to probe its codec (seconds of delay, and our records, which hold
// HEVC parameter sets, probe as video), and it hides the continuity errors a receiver needs
// to say what it lost. 188-byte packets; PAT, PMT, PES reassembly, continuity counters.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "stereocast/container.h"

namespace stereocast::bitstream_internal {

inline constexpr std::size_t kTsPacketSize = 188;

struct TsPes {
  enum class Kind { kVideo, kData } kind = Kind::kData;
  std::int64_t pts = -1;  // 90 kHz, -1 when absent
  std::vector<std::uint8_t> data;
  bool damaged = false;  // packets lost inside it (continuity), or cut short
  bool complete = true;  // false: the input ended inside it (a prefix of it is in data)
};

class TsDemuxer {
 public:
  void push(std::span<const std::uint8_t> bytes);
  // No more input: PES packets in progress come out, marked incomplete.
  void close();
  std::optional<TsPes> next();
  // Bytes skipped to regain packet sync, packets with continuity errors so far.
  std::uint64_t skipped_bytes() const { return skipped_; }
  std::uint64_t continuity_errors() const { return continuity_errors_; }
  std::uint64_t bytes_in() const { return bytes_in_; }
  // Bytes of a last, incomplete packet at close() (a cut file); 0 otherwise.
  std::size_t cut_packet_bytes() const { return cut_; }
  bool saw_programme() const { return !streams_.empty(); }
  bool saw_data_stream() const;

 private:
  struct Stream {
    TsPes::Kind kind = TsPes::Kind::kData;
    int continuity = -1;
    bool in_pes = false;
    std::size_t expected = 0;  // PES_packet_length's payload bytes; 0 = until the next start
    TsPes pes;
    std::vector<std::uint8_t> header;  // the PES header until its PTS is parsed
  };
  void packet(std::span<const std::uint8_t> p);
  void section(int pid, std::span<const std::uint8_t> payload, bool unit_start);
  void pes_payload(Stream& s, std::span<const std::uint8_t> payload, bool unit_start);
  void finish_pes(Stream& s, bool complete);

  std::vector<std::uint8_t> pending_;
  std::map<int, Stream> streams_;  // elementary PIDs of the programme
  int pmt_pid_ = -1;
  std::vector<TsPes> out_;
  std::size_t out_next_ = 0;
  std::uint64_t skipped_ = 0, continuity_errors_ = 0, bytes_in_ = 0;
  std::size_t cut_ = 0;
};

}  // namespace stereocast::bitstream_internal
