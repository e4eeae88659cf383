// Colour conversion and δ mapping of the video profile (spec §13.4-13.6).
#include "video_planes.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plane_coding.h"

namespace stereocast::bitstream_internal {
namespace {

std::uint8_t clip8(int v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); }

// BT.709 (Kr = 0.2126, Kb = 0.0722) for limited-range 8-bit samples, as integers of 2^-13:
// 255/219, 2(1−Kr)·255/224, 2Kb(1−Kb)/Kg·255/224, 2Kr(1−Kr)/Kg·255/224, 2(1−Kb)·255/224.
constexpr int kY = 9539, kRv = 14686, kGu = 1747, kGv = 4366, kBu = 17305;

}  // namespace

VideoPicture texture_to_picture(const Image& t) {
  const PictureFormat f = texture_picture_format(t.width(), t.height());
  VideoPicture p;
  p.bit_depth = 8;
  p.y = SamplePlane(f.width, f.height);
  // Full-resolution chroma in float first, then the chroma filter.
  Plane<float> cb(f.width, f.height), cr(f.width, f.height);
  for (int y = 0; y < f.height; ++y) {
    const std::uint8_t* row = t.row(std::min(y, t.height() - 1));
    for (int x = 0; x < f.width; ++x) {
      const std::uint8_t* px = row + 3 * std::min(x, t.width() - 1);
      const double r = px[0], g = px[1], b = px[2];
      const double luma = 0.2126 * r + 0.7152 * g + 0.0722 * b;
      p.y.at(x, y) = static_cast<std::uint16_t>(std::lround(16 + luma * 219.0 / 255.0));
      cb.at(x, y) = static_cast<float>((b - luma) / 1.8556 * 224.0 / 255.0);
      cr.at(x, y) = static_cast<float>((r - luma) / 1.5748 * 224.0 / 255.0);
    }
  }
  const int cw = f.width / 2, ch = f.height / 2;
  p.cb = SamplePlane(cw, ch);
  p.cr = SamplePlane(cw, ch);
  for (int j = 0; j < ch; ++j)
    for (int i = 0; i < cw; ++i) {
      const int x = 2 * i, xl = std::max(x - 1, 0), xr = std::min(x + 1, f.width - 1);
      const auto filtered = [&](const Plane<float>& c) {
        double s = 0;
        for (int y : {2 * j, 2 * j + 1}) s += c.at(xl, y) + 2.0 * c.at(x, y) + c.at(xr, y);
        return static_cast<std::uint16_t>(std::clamp(std::lround(128 + s / 8.0), 0L, 255L));
      };
      p.cb.at(i, j) = filtered(cb);
      p.cr.at(i, j) = filtered(cr);
    }
  return p;
}

void picture_to_texture(const VideoPicture& p, Image& t) {
  const int cw = p.cb.width(), ch = p.cb.height(), w = t.width();
  // Two passes per row, each a straight loop the compiler vectorises: the chroma at every
  // pixel (×16), then the matrix.
  std::vector<int> cb4(static_cast<std::size_t>(cw)), cr4(static_cast<std::size_t>(cw));
  std::vector<int> u(static_cast<std::size_t>(2 * cw)), v(static_cast<std::size_t>(2 * cw));
  std::vector<std::uint8_t> r(static_cast<std::size_t>(w)), g(r.size()), b(r.size());
  for (int y = 0; y < t.height(); ++y) {
    // Vertically: chroma sits between luma rows 2k and 2k+1, so weights 3/4 and 1/4.
    const int k = y >> 1;
    const int nb = (y & 1) ? std::min(k + 1, ch - 1) : std::max(k - 1, 0);
    const std::uint16_t *cb_k = p.cb.row(k), *cb_n = p.cb.row(nb);
    const std::uint16_t *cr_k = p.cr.row(k), *cr_n = p.cr.row(nb);
    for (int i = 0; i < cw; ++i) {
      cb4[i] = 3 * cb_k[i] + cb_n[i];
      cr4[i] = 3 * cr_k[i] + cr_n[i];
    }
    // Horizontally: co-sited with even columns, the mean of two neighbours at odd ones.
    for (int j = 0; j < cw; ++j) {
      const int jr = std::min(j + 1, cw - 1);
      u[2 * j] = 4 * cb4[j] - 2048;
      u[2 * j + 1] = 2 * (cb4[j] + cb4[jr]) - 2048;
      v[2 * j] = 4 * cr4[j] - 2048;
      v[2 * j + 1] = 2 * (cr4[j] + cr4[jr]) - 2048;
    }
    // The matrix into planar rows, then the bytes interleaved: with the three-byte stores in
    // the matrix's loop, the compiler vectorises neither.
    const std::uint16_t* luma = p.y.row(y);
    for (int x = 0; x < w; ++x) {
      const int yv = kY * 16 * (luma[x] - 16);
      r[x] = clip8((yv + kRv * v[x] + (1 << 16)) >> 17);
      g[x] = clip8((yv - kGu * u[x] - kGv * v[x] + (1 << 16)) >> 17);
      b[x] = clip8((yv + kBu * u[x] + (1 << 16)) >> 17);
    }
    std::uint8_t* out = t.row(y);
    for (int x = 0; x < w; ++x) {
      out[3 * x + 0] = r[x];
      out[3 * x + 1] = g[x];
      out[3 * x + 2] = b[x];
    }
  }
}

DeltaPlaneHeader choose_video_delta_mapping(std::span<const DeltaMap* const> period) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const DeltaMap* d : period)
    for (std::size_t i = 0; i < d->size(); ++i) {
      const float v = d->data()[i];
      if (std::isnan(v)) continue;
      lo = std::min(lo, double(v));
      hi = std::max(hi, double(v));
    }
  DeltaPlaneHeader h;
  h.coding = DeltaCoding::kVideo;
  if (!(lo <= hi)) return h;
  h.offset = lo;
  h.step = hi > lo ? (hi - lo) / kVideoDeltaMaxCode : 1.0;
  while (lo + h.step * kVideoDeltaMaxCode < hi) h.step = std::nextafter(h.step, 1e300);
  return h;
}

VideoPicture delta_to_picture(const DeltaMap& d, const DeltaPlaneHeader& m) {
  const PictureFormat f = delta_picture_format(d.width(), d.height());
  VideoPicture p;
  p.bit_depth = 10;
  p.y = SamplePlane(f.width, f.height);
  for (int y = 0; y < f.height; ++y) {
    const float* row = d.row(std::min(y, d.height() - 1));
    std::uint16_t* out = p.y.row(y);
    std::uint16_t last = y > 0 ? p.y.at(0, y - 1) : 0;
    for (int x = 0; x < f.width; ++x) {
      const float v = row[std::min(x, d.width() - 1)];
      if (!std::isnan(v)) {
        const long c = std::lround((double(v) - m.offset) / m.step);
        last = static_cast<std::uint16_t>(std::clamp(c, 0L, long{kVideoDeltaMaxCode}));
      }
      out[x] = last;
    }
  }
  return p;
}

std::vector<std::uint8_t> encode_unknown_mask(const DeltaMap& d, int level) {
  std::vector<std::uint8_t> bits(mask_bytes(d.size()), 0);
  for (std::size_t i = 0; i < d.size(); ++i)
    if (std::isnan(d.data()[i])) set_mask_bit(bits.data(), i);
  return zstd_compress(bits, level);
}

ParseStatus picture_to_delta(const VideoPicture& p, std::span<const std::uint8_t> mask,
                             const DeltaPlaneHeader& m, DeltaMap& d,
                             std::uint64_t& unknown_samples) {
  const std::size_t n = d.size();
  std::vector<std::uint8_t> bits(mask_bytes(n));
  if (auto e = zstd_decompress_exact(mask, bits)) return e;
  if (!mask_padding_clear(bits.data(), n))
    return ParseError{StreamErrorId::kPlaneDecodeFailed, "δ mask padding bits not 0"};
  std::vector<float> table(kVideoDeltaMaxCode + 1);
  for (std::size_t c = 0; c < table.size(); ++c)
    table[c] = delta_of_code(m, static_cast<std::uint16_t>(c));
  unknown_samples = 0;
  std::size_t i = 0;
  for (int y = 0; y < d.height(); ++y) {
    const std::uint16_t* codes = p.y.row(y);
    float* out = d.row(y);
    for (int x = 0; x < d.width(); ++x, ++i) {
      const bool unknown = mask_bit(bits.data(), i);
      unknown_samples += unknown;
      // The decoder's samples have 10 bits: the table covers every code.
      out[x] = unknown ? kUnknownDelta : table[codes[x] & kVideoDeltaMaxCode];
    }
  }
  return std::nullopt;
}

std::vector<std::uint8_t> picture_bytes(const VideoPicture& p) {
  std::vector<std::uint8_t> out;
  const bool wide = p.bit_depth > 8;
  for (const SamplePlane* plane : {&p.y, &p.cb, &p.cr})
    for (std::size_t i = 0; i < plane->size(); ++i) {
      const std::uint16_t v = plane->data()[i];
      out.push_back(static_cast<std::uint8_t>(v & 0xFF));
      if (wide) out.push_back(static_cast<std::uint8_t>(v >> 8));
    }
  return out;
}

}  // namespace stereocast::bitstream_internal
