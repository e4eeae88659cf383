// Colour conversion and δ mapping of the video profile (spec §13.4-13.6).
#include "video_planes.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plane_coding.h"
#include "video_rows.h"

namespace stereocast::bitstream_internal {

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
  const VideoRowKernels& kernels = video_row_kernels();
  thread_local std::vector<std::int32_t> scratch;
  scratch.resize(std::max(scratch.size(), texture_row_scratch(cw, w)));
  for (int y = 0; y < t.height(); ++y) {
    // Chroma sits between luma rows 2k and 2k+1: row k weighs 3/4, its neighbour toward y 1/4.
    const int k = y >> 1;
    const int n = (y & 1) ? std::min(k + 1, ch - 1) : std::max(k - 1, 0);
    kernels.texture_row(p.y.row(y), p.cb.row(k), p.cb.row(n), p.cr.row(k), p.cr.row(n), cw, w,
                        scratch.data(), t.row(y));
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
  const VideoRowKernels& kernels = video_row_kernels();
  for (int y = 0; y < d.height(); ++y)
    unknown_samples +=
        kernels.delta_row(p.y.row(y), bits.data(), static_cast<std::size_t>(y) * d.width(),
                          d.width(), table.data(), d.row(y));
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
