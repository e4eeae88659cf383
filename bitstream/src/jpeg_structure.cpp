// The marker structure of a JPEG texture plane (spec §6.3), checked by the reader itself so
// that what counts as damage does not depend on which JPEG library decodes the plane.
#include <array>

#include "plane_coding.h"

namespace stereocast::bitstream_internal {
namespace {

ParseError bad(const std::string& what) {
  return {StreamErrorId::kPlaneDecodeFailed, "JPEG structure: " + what};
}

struct Component {
  int id = 0, h = 0, v = 0, tq = 0;
  bool scanned = false;
};

struct Checker {
  std::span<const std::uint8_t> d;
  std::size_t pos = 0;
  std::uint32_t width = 0, height = 0;
  std::array<bool, 4> quant{};
  std::array<std::array<bool, 4>, 2> huff{};  // [class: 0 DC, 1 AC][id]
  unsigned restart_interval = 0;
  bool have_frame = false;
  std::array<Component, 3> comps{};
  int hmax = 1, vmax = 1;

  unsigned u16(std::size_t at) const { return unsigned(d[at]) << 8 | d[at + 1]; }
  static unsigned u16(std::span<const std::uint8_t> p, std::size_t at) {
    return unsigned(p[at]) << 8 | p[at + 1];
  }

  // The next marker, skipping fill bytes (0xFF) before it. -1 when none is there.
  int marker() {
    if (pos >= d.size() || d[pos] != 0xFF) return -1;
    while (pos < d.size() && d[pos] == 0xFF) ++pos;
    if (pos >= d.size()) return -1;
    return d[pos++];
  }

  // A marker segment's payload (after its length field), or an error.
  ParseStatus segment(std::span<const std::uint8_t>& payload) {
    if (d.size() - pos < 2) return bad("segment length past the end");
    const unsigned length = u16(pos);
    if (length < 2 || d.size() - pos < length) return bad("segment length outside the data");
    payload = d.subspan(pos + 2, length - 2);
    pos += length;
    return std::nullopt;
  }

  ParseStatus dqt(std::span<const std::uint8_t> p) {
    for (std::size_t at = 0; at < p.size();) {
      const unsigned pq = p[at] >> 4, tq = p[at] & 15;
      const std::size_t n = pq == 0 ? 64 : 128;
      if (pq > 1 || tq > 3 || p.size() - at - 1 < n) return bad("DQT table malformed");
      quant[tq] = true;
      at += 1 + n;
    }
    return p.empty() ? bad("empty DQT") : ParseStatus{};
  }

  ParseStatus dht(std::span<const std::uint8_t> p) {
    for (std::size_t at = 0; at < p.size();) {
      if (p.size() - at < 17) return bad("DHT table malformed");
      const unsigned tc = p[at] >> 4, th = p[at] & 15;
      std::size_t count = 0;
      for (int i = 1; i <= 16; ++i) count += p[at + i];
      if (tc > 1 || th > 3 || count > 256 || p.size() - at - 17 < count)
        return bad("DHT table malformed");
      huff[tc][th] = true;
      at += 17 + count;
    }
    return p.empty() ? bad("empty DHT") : ParseStatus{};
  }

  ParseStatus sof(std::span<const std::uint8_t> p) {
    if (have_frame) return bad("a second frame header");
    if (p.size() != 6 + 3 * 3 || p[5] != 3) return bad("frame header not of 3 components");
    if (p[0] != 8) return bad("sample precision not 8 bits");
    if (u16(p, 1) != height || u16(p, 3) != width)  // Y = 0 (a DNL marker) is refused too
      return bad("frame is " + std::to_string(u16(p, 3)) + "x" + std::to_string(u16(p, 1)) +
                 ", the view " + std::to_string(width) + "x" + std::to_string(height));
    for (int c = 0; c < 3; ++c) {
      Component& k = comps[c];
      k.id = p[6 + 3 * c];
      k.h = p[7 + 3 * c] >> 4;
      k.v = p[7 + 3 * c] & 15;
      k.tq = p[8 + 3 * c];
      if (k.h < 1 || k.h > 4 || k.v < 1 || k.v > 4 || k.tq > 3)
        return bad("component sampling factors or table outside the standard's range");
      for (int o = 0; o < c; ++o)
        if (comps[o].id == k.id) return bad("two components with one identifier");
      hmax = std::max(hmax, k.h);
      vmax = std::max(vmax, k.v);
    }
    have_frame = true;
    return std::nullopt;
  }

  // A scan header, then its entropy-coded data up to the next marker that is not RSTn.
  ParseStatus sos(std::span<const std::uint8_t> p) {
    if (!have_frame) return bad("scan before the frame header");
    const unsigned ns = p.empty() ? 0 : p[0];
    if (ns < 1 || ns > 3 || p.size() != 4 + 2 * ns) return bad("scan header malformed");
    int blocks = 0;
    Component* only = nullptr;
    for (unsigned i = 0; i < ns; ++i) {
      Component* k = nullptr;
      for (Component& c : comps)
        if (c.id == p[1 + 2 * i]) k = &c;
      if (!k || k->scanned) return bad("scan of an unknown or already coded component");
      const unsigned td = p[2 + 2 * i] >> 4, ta = p[2 + 2 * i] & 15;
      if (td > 3 || ta > 3 || !huff[0][td] || !huff[1][ta] || !quant[k->tq])
        return bad("scan refers to a table not defined before it");
      k->scanned = true;
      blocks += k->h * k->v;
      only = k;
    }
    const std::size_t s = 1 + 2 * ns;
    if (p[s] != 0 || p[s + 1] != 63 || p[s + 2] != 0) return bad("scan is not sequential");
    if (ns > 1 && blocks > 10) return bad("more than 10 blocks per MCU");
    // MCUs of the scan (ISO/IEC 10918-1 A.2): a single component's blocks, or interleaved.
    const auto ceil_div = [](std::uint64_t a, std::uint64_t b) { return (a + b - 1) / b; };
    const std::uint64_t mcus =
        ns == 1 ? ceil_div(ceil_div(std::uint64_t{width} * only->h, hmax), 8) *
                      ceil_div(ceil_div(std::uint64_t{height} * only->v, vmax), 8)
                : ceil_div(width, 8u * hmax) * ceil_div(height, 8u * vmax);
    const std::uint64_t restarts = restart_interval ? ceil_div(mcus, restart_interval) - 1 : 0;
    std::uint64_t seen = 0;
    for (;;) {  // entropy-coded data: 0xFF is followed by 0x00 (stuffing) or starts a marker
      while (pos < d.size() && d[pos] != 0xFF) ++pos;
      if (d.size() - pos < 2) return bad("entropy-coded data runs to the end");
      if (d[pos + 1] == 0x00) {
        pos += 2;
        continue;
      }
      std::size_t m = pos + 1;
      while (m < d.size() && d[m] == 0xFF) ++m;
      if (m >= d.size()) return bad("entropy-coded data runs to the end");
      if (d[m] < 0xD0 || d[m] > 0xD7) break;  // the marker after the scan
      if (d[m] - 0xD0u != seen % 8) return bad("restart markers out of sequence");
      ++seen;
      pos = m + 1;
    }
    if (seen != restarts)
      return bad(std::to_string(seen) + " restart markers where the scan needs " +
                 std::to_string(restarts));
    return std::nullopt;
  }

  ParseStatus run() {
    if (d.size() < 2 || d[0] != 0xFF || d[1] != 0xD8) return bad("no SOI marker first");
    pos = 2;
    for (;;) {
      const int m = marker();
      if (m < 0) return bad("bytes where a marker must be");
      if (m == 0xD9) break;  // EOI
      std::span<const std::uint8_t> p;
      if (auto e = segment(p)) return e;
      ParseStatus e;
      if (m == 0xDB) {
        e = dqt(p);
      } else if (m == 0xC4) {
        e = dht(p);
      } else if (m == 0xDD) {
        if (p.size() != 2) return bad("DRI malformed");
        restart_interval = u16(p, 0);
      } else if (m == 0xC0 || m == 0xC1) {
        e = sof(p);
      } else if (m == 0xDA) {
        e = sos(p);
      } else if (!((m >= 0xE0 && m <= 0xEF) || m == 0xFE)) {  // APPn and COM are skipped
        return bad("marker 0x" +
                   std::string{"0123456789ABCDEF"[m >> 4], "0123456789ABCDEF"[m & 15]} +
                   " is not allowed (spec §6.3)");
      }
      if (e) return e;
    }
    for (const Component& c : comps)
      if (!have_frame || !c.scanned) return bad("EOI before every component is coded");
    if (pos != d.size()) return bad("bytes after EOI");
    return std::nullopt;
  }
};

}  // namespace

ParseStatus check_jpeg_structure(std::span<const std::uint8_t> data, std::uint32_t width,
                                 std::uint32_t height) {
  Checker c;
  c.d = data;
  c.width = width;
  c.height = height;
  return c.run();
}

}  // namespace stereocast::bitstream_internal
