#include "stereocast/stereo_layout.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstring>

namespace stereocast {
namespace {

struct LinearTables {
  std::array<float, 256> to_linear;
  // sRGB code of a linear value, indexed by round(value * 4095).
  std::array<std::uint8_t, 4096> to_srgb;
};

const LinearTables& linear_tables() {
  static const LinearTables tables = [] {
    LinearTables t;
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      t.to_linear[i] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    for (int i = 0; i < 4096; ++i) {
      const double l = i / 4095.0;
      const double c = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
      t.to_srgb[i] = std::uint8_t(std::lround(std::clamp(c, 0.0, 1.0) * 255));
    }
    return t;
  }();
  return tables;
}

// Dubois' red-cyan matrices (rows: output R, G, B; columns: input R, G, B).
constexpr float kDuboisLeft[3][3] = {
    {0.437f, 0.449f, 0.164f}, {-0.062f, -0.062f, -0.024f}, {-0.048f, -0.050f, -0.017f}};
constexpr float kDuboisRight[3][3] = {
    {-0.011f, -0.032f, -0.007f}, {0.377f, 0.761f, 0.009f}, {-0.026f, -0.093f, 1.234f}};

void copy_into(const Image& src, Image& dst, int x0, int y0) {
  for (int y = 0; y < src.height(); ++y)
    std::memcpy(&dst.at(x0, y0 + y), src.row(y), std::size_t(src.width()) * 3);
}

}  // namespace

std::optional<StereoLayout> parse_stereo_layout(std::string_view name) {
  for (StereoLayout l : {StereoLayout::kSeparate, StereoLayout::kTopBottom,
                         StereoLayout::kSideBySide, StereoLayout::kAnaglyph})
    if (stereo_layout_name(l) == name) return l;
  return std::nullopt;
}

std::string_view stereo_layout_name(StereoLayout layout) {
  switch (layout) {
    case StereoLayout::kSeparate:
      return "separate";
    case StereoLayout::kTopBottom:
      return "top-bottom";
    case StereoLayout::kSideBySide:
      return "side-by-side";
    case StereoLayout::kAnaglyph:
      return "anaglyph";
  }
  return "?";
}

Image dubois_anaglyph(const Image& left, const Image& right) {
  assert(left.same_size(right) && left.channels() == 3 && right.channels() == 3);
  const LinearTables& t = linear_tables();
  Image out(left.width(), left.height(), 3);
  const std::size_t pixels = std::size_t(left.width()) * left.height();
  for (std::size_t i = 0; i < pixels; ++i) {
    const std::uint8_t* l = left.data() + 3 * i;
    const std::uint8_t* r = right.data() + 3 * i;
    const float ll[3] = {t.to_linear[l[0]], t.to_linear[l[1]], t.to_linear[l[2]]};
    const float rl[3] = {t.to_linear[r[0]], t.to_linear[r[1]], t.to_linear[r[2]]};
    for (int c = 0; c < 3; ++c) {
      float v = 0;
      for (int k = 0; k < 3; ++k) v += kDuboisLeft[c][k] * ll[k] + kDuboisRight[c][k] * rl[k];
      out.data()[3 * i + c] = t.to_srgb[std::size_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 4095))];
    }
  }
  return out;
}

Image compose_stereo(const Image& left, const Image& right, StereoLayout layout) {
  assert(left.same_size(right) && layout != StereoLayout::kSeparate);
  const int w = left.width(), h = left.height();
  switch (layout) {
    case StereoLayout::kTopBottom: {
      Image out(w, 2 * h, 3);
      copy_into(left, out, 0, 0);
      copy_into(right, out, 0, h);
      return out;
    }
    case StereoLayout::kSideBySide: {
      Image out(2 * w, h, 3);
      copy_into(left, out, 0, 0);
      copy_into(right, out, w, 0);
      return out;
    }
    case StereoLayout::kAnaglyph:
      return dubois_anaglyph(left, right);
    case StereoLayout::kSeparate:
      break;
  }
  return {};
}

}  // namespace stereocast
