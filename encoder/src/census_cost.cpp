#include "census_cost.h"

#include <algorithm>

#include "dense_rows.h"
#include "parallel_rows.h"

namespace stereocast::encoder_internal {

namespace {
constexpr int kHalfWidth = 4, kHalfHeight = 3;
}  // namespace

GreyImage to_grey(const Image& rgb) {
  GreyImage grey(rgb.width(), rgb.height());
  const std::uint8_t* in = rgb.data();
  std::uint8_t* out = grey.data();
  for (std::size_t i = 0; i < grey.size(); ++i, in += 3)
    out[i] = static_cast<std::uint8_t>((299 * in[0] + 587 * in[1] + 114 * in[2] + 500) / 1000);
  return grey;
}

namespace {

std::uint64_t census_at(const GreyImage& grey, int x, int y) {
  const int w = grey.width(), h = grey.height();
  const std::uint8_t centre = grey.at(x, y);
  std::uint64_t code = 0;
  for (int dy = -kHalfHeight; dy <= kHalfHeight; ++dy) {
    const std::uint8_t* row = grey.row(std::clamp(y + dy, 0, h - 1));
    for (int dx = -kHalfWidth; dx <= kHalfWidth; ++dx) {
      if (dx == 0 && dy == 0) continue;
      code = (code << 1) | (row[std::clamp(x + dx, 0, w - 1)] < centre ? 1u : 0u);
    }
  }
  return code;
}

}  // namespace

CensusImage census_transform_reference(const GreyImage& grey, int threads) {
  const int w = grey.width(), h = grey.height();
  CensusImage census(w, h);
  parallel_rows(threads, h, [&](int y) {
    for (int x = 0; x < w; ++x) census.row(y)[x] = census_at(grey, x, y);
  });
  return census;
}

CensusImage census_transform(const GreyImage& grey, int threads) {
  const int w = grey.width(), h = grey.height();
  if (w <= 2 * kHalfWidth) return census_transform_reference(grey, threads);
  CensusImage census(w, h);
  // Columns [kHalfWidth, w − kHalfWidth) never clamp in x; rows clamp the same way for
  // every pixel of a row, so the row pointers take care of y.
  const int begin = kHalfWidth, end = w - kHalfWidth;
  parallel_rows(threads, h, [&](int y) {
    std::uint64_t* out = census.row(y);
    const std::uint8_t* centre = grey.row(y);
    for (int x = begin; x < end; ++x) out[x] = 0;
    for (int dy = -kHalfHeight; dy <= kHalfHeight; ++dy) {
      const std::uint8_t* row = grey.row(std::clamp(y + dy, 0, h - 1));
      for (int dx = -kHalfWidth; dx <= kHalfWidth; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const std::uint8_t* neighbour = row + dx;
        for (int x = begin; x < end; ++x)
          out[x] = (out[x] << 1) | static_cast<std::uint64_t>(neighbour[x] < centre[x]);
      }
    }
    for (int x = 0; x < begin; ++x) out[x] = census_at(grey, x, y);
    for (int x = end; x < w; ++x) out[x] = census_at(grey, x, y);
  });
  return census;
}

CostVolume census_cost_volume(const CensusImage& left, const CensusImage& right,
                              DisparityRange range, int threads) {
  CostVolume volume;
  volume.width = left.width();
  volume.height = left.height();
  volume.range = range;
  const int count = range.count();
  volume.cost.resize(static_cast<std::size_t>(volume.width) * volume.height * count);
  const DenseRowKernels& kernels = dense_row_kernels();
  parallel_rows(threads, volume.height, [&](int y) {
    kernels.volume_row(left.row(y), right.row(y), volume.width, range.min, count,
                       volume.cost.data() + static_cast<std::size_t>(y) * volume.width * count);
  });
  return volume;
}

}  // namespace stereocast::encoder_internal
