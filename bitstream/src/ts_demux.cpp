#include "ts_demux.h"

#include <algorithm>

namespace stereocast::bitstream_internal {

constexpr std::uint8_t kSyncByte = 0x47;
constexpr int kStreamTypeHevc = 0x24, kStreamTypePrivate = 0x06;

struct PacketFields {
  int pid = 0;
  bool unit_start = false, error = false, discontinuity = false, has_payload = false;
  int continuity = 0;
  std::span<const std::uint8_t> payload;
};

std::optional<PacketFields> fields(std::span<const std::uint8_t> p) {
  if (p.size() != kTsPacketSize || p[0] != kSyncByte) return std::nullopt;
  PacketFields f;
  f.error = p[1] & 0x80;
  f.unit_start = p[1] & 0x40;
  f.pid = ((p[1] & 0x1F) << 8) | p[2];
  const int control = (p[3] >> 4) & 3;
  f.continuity = p[3] & 0x0F;
  std::size_t start = 4;
  if (control & 2) {
    const std::size_t length = p[4];
    if (5 + length > kTsPacketSize) return std::nullopt;
    f.discontinuity = length > 0 && (p[5] & 0x80);
    start = 5 + length;
  }
  f.has_payload = (control & 1) && start < kTsPacketSize;
  if (f.has_payload) f.payload = p.subspan(start);
  return f;
}

// The PTS of a PES header at the start of `payload`, and where its payload begins.
struct PesHeader {
  std::int64_t pts = -1;
  std::size_t payload_start = 0;
  std::size_t packet_length = 0;  // PES_packet_length
};

std::optional<PesHeader> pes_header(std::span<const std::uint8_t> d) {
  if (d.size() < 9 || d[0] != 0 || d[1] != 0 || d[2] != 1) return std::nullopt;
  PesHeader h;
  h.packet_length = std::size_t(d[4]) << 8 | d[5];
  const std::size_t header_length = d[8];
  if (9 + header_length > d.size()) return std::nullopt;
  if ((d[7] & 0x80) && header_length >= 5)
    h.pts = std::int64_t(d[9] & 0x0E) << 29 | std::int64_t(d[10]) << 22 |
            std::int64_t(d[11] & 0xFE) << 14 | std::int64_t(d[12]) << 7 | (d[13] >> 1);
  h.payload_start = 9 + header_length;
  return h;
}

bool TsDemuxer::saw_data_stream() const {
  return std::any_of(streams_.begin(), streams_.end(),
                     [](const auto& s) { return s.second.kind == TsPes::Kind::kData; });
}

void TsDemuxer::push(std::span<const std::uint8_t> bytes) {
  bytes_in_ += bytes.size();
  pending_.insert(pending_.end(), bytes.begin(), bytes.end());
  std::size_t i = 0;
  while (pending_.size() - i >= kTsPacketSize) {
    if (pending_[i] != kSyncByte ||
        (pending_.size() - i > kTsPacketSize && pending_[i + kTsPacketSize] != kSyncByte)) {
      ++i, ++skipped_;  // lost packet sync: look for the next sync byte that repeats
      continue;
    }
    packet(std::span<const std::uint8_t>(pending_).subspan(i, kTsPacketSize));
    i += kTsPacketSize;
  }
  pending_.erase(pending_.begin(), pending_.begin() + std::ptrdiff_t(i));
}

void TsDemuxer::close() {
  cut_ = pending_.size();
  pending_.clear();
  // An unbounded PES ends with the input; one cut by a partial packet does not.
  for (auto& [pid, s] : streams_)
    if (s.in_pes) finish_pes(s, s.expected == 0 && cut_ == 0);
}

std::optional<TsPes> TsDemuxer::next() {
  if (out_next_ == out_.size()) {
    out_.clear();
    out_next_ = 0;
    return std::nullopt;
  }
  return std::move(out_[out_next_++]);
}

void TsDemuxer::packet(std::span<const std::uint8_t> p) {
  const std::optional<PacketFields> f = fields(p);
  if (!f) return;
  if (f->pid == 0 || f->pid == pmt_pid_) {
    if (f->has_payload && !f->error) section(f->pid, f->payload, f->unit_start);
    return;
  }
  const auto found = streams_.find(f->pid);
  if (found == streams_.end()) return;
  Stream& s = found->second;
  if (!f->has_payload) return;  // the counter only counts packets with payload
  if (s.continuity >= 0 && !f->discontinuity) {
    if (f->continuity == s.continuity) return;  // a duplicate packet (allowed once)
    if (f->continuity != ((s.continuity + 1) & 0x0F)) {
      ++continuity_errors_;
      s.pes.damaged = true;
    }
  }
  s.continuity = f->continuity;
  if (f->error) s.pes.damaged = true;
  pes_payload(s, f->payload, f->unit_start);
}

void TsDemuxer::section(int pid, std::span<const std::uint8_t> payload, bool unit_start) {
  if (!unit_start || payload.empty()) return;
  const std::size_t pointer = payload[0];
  if (1 + pointer + 8 > payload.size()) return;
  const std::span<const std::uint8_t> t = payload.subspan(1 + pointer);
  const std::size_t length = std::size_t(t[1] & 0x0F) << 8 | t[2];
  if (3 + length > t.size() || length < 9) return;
  const std::size_t end = 3 + length - 4;  // before the CRC
  if (pid == 0 && t[0] == 0x00) {
    for (std::size_t i = 8; i + 4 <= end; i += 4) {
      const int program = t[i] << 8 | t[i + 1];
      if (program != 0) {
        pmt_pid_ = (t[i + 2] & 0x1F) << 8 | t[i + 3];
        return;
      }
    }
  } else if (pid == pmt_pid_ && t[0] == 0x02) {
    const std::size_t info = std::size_t(t[10] & 0x0F) << 8 | t[11];
    for (std::size_t i = 12 + info; i + 5 <= end;) {
      const int type = t[i], es_pid = (t[i + 1] & 0x1F) << 8 | t[i + 2];
      const std::size_t es_info = std::size_t(t[i + 3] & 0x0F) << 8 | t[i + 4];
      if ((type == kStreamTypeHevc || type == kStreamTypePrivate) && !streams_.count(es_pid))
        streams_[es_pid].kind = type == kStreamTypeHevc ? TsPes::Kind::kVideo : TsPes::Kind::kData;
      i += 5 + es_info;
    }
  }
}

void TsDemuxer::pes_payload(Stream& s, std::span<const std::uint8_t> payload, bool unit_start) {
  if (unit_start) {
    if (s.in_pes) finish_pes(s, s.expected == 0);
    // A continuity error found at this very packet concerned the PES before it.
    const std::optional<PesHeader> h = pes_header(payload);
    s.pes = TsPes{};
    s.pes.kind = s.kind;
    if (!h) return;  // not a PES start we can read: wait for the next
    s.in_pes = true;
    s.pes.pts = h->pts;
    const std::size_t header_bytes = h->payload_start - 6;  // counted by PES_packet_length
    s.expected = h->packet_length > header_bytes ? h->packet_length - header_bytes : 0;
    payload = payload.subspan(h->payload_start);
  } else if (!s.in_pes) {
    s.pes.damaged = false;
    return;  // joined inside a PES: its start is lost
  }
  s.pes.data.insert(s.pes.data.end(), payload.begin(), payload.end());
  if (s.expected > 0 && s.pes.data.size() >= s.expected) {
    s.pes.data.resize(s.expected);
    finish_pes(s, true);
  }
}

void TsDemuxer::finish_pes(Stream& s, bool complete) {
  s.pes.complete = complete;
  out_.push_back(std::move(s.pes));
  s.pes = TsPes{};
  s.pes.kind = s.kind;
  s.in_pes = false;
}

}  // namespace stereocast::bitstream_internal

namespace stereocast {

std::optional<TsPacketInfo> ts_packet_info(std::span<const std::uint8_t> packet) {
  const std::optional<bitstream_internal::PacketFields> f = bitstream_internal::fields(packet);
  if (!f) return std::nullopt;
  TsPacketInfo info;
  info.pid = f->pid;
  info.unit_start = f->unit_start;
  if (f->unit_start && f->has_payload)
    if (const std::optional<bitstream_internal::PesHeader> h =
            bitstream_internal::pes_header(f->payload);
        h && h->pts >= 0)
      info.pts = h->pts;
  return info;
}

}  // namespace stereocast
