#include "edge_aware_smoothing.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>
#include <vector>

#include "dense_rows.h"
#include "parallel_rows.h"

namespace stereocast::encoder_internal {

namespace {

struct WeightTables {
  std::vector<float> colour;   // by the sum of |Δ| over the 3 channels, 0..765
  std::vector<float> spatial;  // by dx² + dy²
};

WeightTables make_tables(const WeightedMedianParameters& p) {
  WeightTables t;
  t.colour.resize(766);
  for (int s = 0; s <= 765; ++s)
    t.colour[s] = static_cast<float>(std::exp(-(s / 3.0) / p.colour_sigma));
  t.spatial.resize(2 * p.radius * p.radius + 1);
  for (std::size_t r2 = 0; r2 < t.spatial.size(); ++r2)
    t.spatial[r2] =
        static_cast<float>(std::exp(-double(r2) / (2 * p.spatial_sigma * p.spatial_sigma)));
  return t;
}

float weighted_median(std::vector<std::pair<float, float>>& samples, float total) {
  std::sort(samples.begin(), samples.end());
  float running = 0;
  for (const auto& [value, weight] : samples) {
    running += weight;
    if (running >= 0.5f * total) return value;
  }
  return samples.back().first;
}

}  // namespace

void weighted_median_at_reference(DisparityMap& disparity, const Mask& targets, const Image& guide,
                                  const WeightedMedianParameters& parameters, int threads) {
  const DisparityMap source = disparity;
  const WeightTables tables = make_tables(parameters);
  const int w = disparity.width(), h = disparity.height(), r = parameters.radius;
  parallel_rows(threads, h, [&](int y) {
    std::vector<std::pair<float, float>> samples;
    for (int x = 0; x < w; ++x) {
      if (!targets.at(x, y)) continue;
      const std::uint8_t* centre = &guide.at(x, y);
      samples.clear();
      float total = 0;
      for (int qy = std::max(0, y - r); qy <= std::min(h - 1, y + r); ++qy) {
        for (int qx = std::max(0, x - r); qx <= std::min(w - 1, x + r); ++qx) {
          if (targets.at(qx, qy)) continue;
          const std::uint8_t* q = &guide.at(qx, qy);
          const int colour =
              std::abs(q[0] - centre[0]) + std::abs(q[1] - centre[1]) + std::abs(q[2] - centre[2]);
          const int r2 = (qx - x) * (qx - x) + (qy - y) * (qy - y);
          const float weight = tables.colour[colour] * tables.spatial[r2];
          samples.emplace_back(source.at(qx, qy), weight);
          total += weight;
        }
      }
      if (total > 0) disparity.at(x, y) = weighted_median(samples, total);
    }
  });
}

namespace {

// A sample as one integer that orders as the pair (value, weight) does: the value's bits made
// to order as the float (negative ones inverted, the others with the sign bit set) above the
// weight's (a weight is >= 0, whose bits already order as it does). −0 is taken as +0 first,
// since the pair calls them equal. One comparison per step of the insertion instead of two.
std::uint64_t sample_key(float value, float weight) {
  std::uint32_t v, w;
  const float canonical = value + 0.0f;  // −0 + 0 = +0
  std::memcpy(&v, &canonical, 4);
  std::memcpy(&w, &weight, 4);
  v = (v & 0x80000000u) ? ~v : (v | 0x80000000u);
  return (std::uint64_t(v) << 32) | w;
}

float key_value(std::uint64_t key) {
  std::uint32_t v = std::uint32_t(key >> 32);
  v = (v & 0x80000000u) ? (v & 0x7fffffffu) : ~v;
  float value;
  std::memcpy(&value, &v, 4);
  return value;
}

float key_weight(std::uint64_t key) {
  const std::uint32_t w = std::uint32_t(key);
  float weight;
  std::memcpy(&weight, &w, 4);
  return weight;
}

}  // namespace

void weighted_median_at(DisparityMap& disparity, const Mask& targets, const Image& guide,
                        const WeightedMedianParameters& parameters, int threads) {
  const DisparityMap source = disparity;
  const WeightTables tables = make_tables(parameters);
  const int w = disparity.width(), h = disparity.height(), r = parameters.radius;
  const int side = 2 * r + 1;
  parallel_rows(threads, h, [&](int y) {
    std::vector<std::uint64_t> sorted(static_cast<std::size_t>(side) * side);
    const std::uint8_t* target_row = targets.row(y);
    for (int x = 0; x < w; ++x) {
      if (!target_row[x]) continue;
      const std::uint8_t* centre = guide.row(y) + 3 * x;
      int count = 0;
      float total = 0;
      const int x0 = std::max(0, x - r), x1 = std::min(w - 1, x + r);
      for (int qy = std::max(0, y - r); qy <= std::min(h - 1, y + r); ++qy) {
        const std::uint8_t* mask = targets.row(qy);
        const std::uint8_t* colours = guide.row(qy);
        const float* values = source.row(qy);
        const int dy2 = (qy - y) * (qy - y);
        for (int qx = x0; qx <= x1; ++qx) {
          if (mask[qx]) continue;
          const std::uint8_t* q = colours + 3 * qx;
          const int colour =
              std::abs(q[0] - centre[0]) + std::abs(q[1] - centre[1]) + std::abs(q[2] - centre[2]);
          const float weight = tables.colour[colour] * tables.spatial[(qx - x) * (qx - x) + dy2];
          const std::uint64_t key = sample_key(values[qx], weight);
          int i = count++;
          for (; i > 0 && key < sorted[i - 1]; --i) sorted[i] = sorted[i - 1];
          sorted[i] = key;
          total += weight;
        }
      }
      if (total <= 0) continue;
      float running = 0, median = key_value(sorted[count - 1]);
      for (int i = 0; i < count; ++i) {
        running += key_weight(sorted[i]);
        if (running >= 0.5f * total) {
          median = key_value(sorted[i]);
          break;
        }
      }
      disparity.at(x, y) = median;
    }
  });
}

void bilateral_mean_refine_reference(DisparityMap& disparity, const Mask& targets,
                                     const Image& guide, const WeightedMedianParameters& parameters,
                                     float within, int threads) {
  const DisparityMap source = disparity;
  const WeightTables tables = make_tables(parameters);
  const int w = disparity.width(), h = disparity.height(), r = parameters.radius;
  parallel_rows(threads, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      if (!targets.at(x, y)) continue;
      const std::uint8_t* centre = &guide.at(x, y);
      const float d0 = source.at(x, y);
      double total = 0, sum = 0;
      for (int qy = std::max(0, y - r); qy <= std::min(h - 1, y + r); ++qy) {
        for (int qx = std::max(0, x - r); qx <= std::min(w - 1, x + r); ++qx) {
          const float d = source.at(qx, qy);
          if (std::abs(d - d0) > within) continue;
          const std::uint8_t* q = &guide.at(qx, qy);
          const int colour =
              std::abs(q[0] - centre[0]) + std::abs(q[1] - centre[1]) + std::abs(q[2] - centre[2]);
          const int r2 = (qx - x) * (qx - x) + (qy - y) * (qy - y);
          const double weight = tables.colour[colour] * tables.spatial[r2];
          sum += weight * d;
          total += weight;
        }
      }
      if (total > 0) disparity.at(x, y) = static_cast<float>(sum / total);
    }
  });
}

void bilateral_mean_refine(DisparityMap& disparity, const Mask& targets, const Image& guide,
                           const WeightedMedianParameters& parameters, float within, int threads) {
  const DisparityMap source = disparity;
  const WeightTables tables = make_tables(parameters);
  const int w = disparity.width(), h = disparity.height(), r = parameters.radius;
  // The guide's channels as planes, so that the row loop reads each with unit stride.
  Plane<std::uint8_t> channels[3] = {Plane<std::uint8_t>(w, h), Plane<std::uint8_t>(w, h),
                                     Plane<std::uint8_t>(w, h)};
  for (std::size_t i = 0; i < std::size_t(w) * h; ++i)
    for (int c = 0; c < 3; ++c) channels[c].data()[i] = guide.data()[3 * i + c];
  const DenseRowKernels& kernels = dense_row_kernels();
  parallel_chunks(threads, h, [&](int begin, int end) {
    std::vector<double> sum(w), total(w);
    for (int y = begin; y < end; ++y) {
      std::fill(sum.begin(), sum.end(), 0.0);
      std::fill(total.begin(), total.end(), 0.0);
      // Offsets in the definition's order (rows, then columns), so that each pixel's terms
      // are added in the same order and its sums are the same numbers.
      for (int qy = std::max(0, y - r); qy <= std::min(h - 1, y + r); ++qy) {
        for (int dx = -r; dx <= r; ++dx) {
          const int x0 = std::max(0, -dx), x1 = std::min(w, w - dx);  // x + dx inside
          if (x0 >= x1) continue;
          const int r2 = dx * dx + (qy - y) * (qy - y);
          kernels.bilateral_offset_row(
              source.row(y) + x0, source.row(qy) + x0 + dx, channels[0].row(y) + x0,
              channels[1].row(y) + x0, channels[2].row(y) + x0, channels[0].row(qy) + x0 + dx,
              channels[1].row(qy) + x0 + dx, channels[2].row(qy) + x0 + dx, tables.colour.data(),
              tables.spatial[r2], within, x1 - x0, sum.data() + x0, total.data() + x0);
        }
      }
      const std::uint8_t* target_row = targets.row(y);
      float* out = disparity.row(y);
      for (int x = 0; x < w; ++x)
        if (target_row[x] && total[x] > 0) out[x] = static_cast<float>(sum[x] / total[x]);
    }
  });
}

}  // namespace stereocast::encoder_internal
