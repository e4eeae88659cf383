#include "sgm.h"

#include <algorithm>
#include <cstdlib>
#include <thread>

namespace stereocast::encoder_internal {

namespace {

// Guard value around every path buffer: large enough never to be a minimum, small enough
// that guard + P1 stays inside int16.
constexpr std::int16_t kGuard = 0x3fff;

// One step of one path at one pixel, over all candidates (the recurrence in sgm.h).
// `prev` has a guard element at prev[-1] and prev[count], so the loop needs no boundary
// case and vectorises. Returns min_k out[k], the next step's prev_min.
inline std::int16_t path_step(const std::uint8_t* __restrict cost,
                              const std::int16_t* __restrict prev, std::int16_t prev_min,
                              std::int16_t p1, std::int16_t p2, std::int16_t* __restrict out,
                              std::uint16_t* __restrict sum, int count) {
  const std::int16_t jump = static_cast<std::int16_t>(prev_min + p2);
  std::int16_t out_min = kGuard;
  for (int k = 0; k < count; ++k) {
    std::int16_t best = std::min(prev[k], jump);
    best = std::min(best, static_cast<std::int16_t>(std::min(prev[k - 1], prev[k + 1]) + p1));
    const auto value = static_cast<std::int16_t>(cost[k] + best - prev_min);
    out[k] = value;
    sum[k] = static_cast<std::uint16_t>(sum[k] + value);
    out_min = std::min(out_min, value);
  }
  return out_min;
}

// The first step of a path (p − r outside the image): L = C.
inline std::int16_t path_start(const std::uint8_t* cost, std::int16_t* out, std::uint16_t* sum,
                               int count) {
  std::int16_t out_min = kGuard;
  for (int k = 0; k < count; ++k) {
    out[k] = cost[k];
    sum[k] = static_cast<std::uint16_t>(sum[k] + cost[k]);
    out_min = std::min(out_min, out[k]);
  }
  return out_min;
}

// Per-row path state: for each pixel, count values framed by guards, and the row minimum.
struct PathRow {
  int stride = 0;
  std::vector<std::int16_t> values;
  std::vector<std::int16_t> minimum;
  PathRow(int width, int count)
      : stride(count + 2),
        values(static_cast<std::size_t>(width) * (count + 2), kGuard),
        minimum(width, 0) {}
  std::int16_t* at(int x) { return values.data() + static_cast<std::size_t>(x) * stride + 1; }
};

// One half of the aggregation: direction +1 runs rows downward and columns rightward with
// the paths from the left, upper left, above and upper right; −1 is its mirror image.
void aggregate_half(const CostVolume& volume, const GreyImage& grey,
                    const SgmParameters& parameters, int direction,
                    std::vector<std::uint16_t>& sum) {
  const int w = volume.width, h = volume.height, n = volume.range.count();
  // Paths 0: along the row; 1: diagonal from x − direction; 2: vertical; 3: diagonal from
  // x + direction. Index 0 needs only the previous pixel of this row.
  PathRow previous[3] = {PathRow(w, n), PathRow(w, n), PathRow(w, n)};
  PathRow current[3] = {PathRow(w, n), PathRow(w, n), PathRow(w, n)};
  PathRow along(1, n), along_next(1, n);
  const auto p1 = static_cast<std::int16_t>(parameters.p1);
  const auto p2_at = [&](int step) {
    const int scaled = parameters.p2 * parameters.edge_scale / (parameters.edge_scale + step);
    return static_cast<std::int16_t>(std::max(parameters.p1 + 1, scaled));
  };
  for (int yi = 0; yi < h; ++yi) {
    const int y = direction > 0 ? yi : h - 1 - yi;
    const int py = y - direction;
    const bool has_previous_row = py >= 0 && py < h;
    for (int xi = 0; xi < w; ++xi) {
      const int x = direction > 0 ? xi : w - 1 - xi;
      const std::uint8_t* cost = volume.at(x, y);
      std::uint16_t* s = sum.data() + (static_cast<std::size_t>(y) * w + x) * n;
      const int g = grey.at(x, y);
      // Along the row.
      if (xi == 0) {
        along_next.minimum[0] = path_start(cost, along_next.at(0), s, n);
      } else {
        const int px = x - direction;
        along_next.minimum[0] =
            path_step(cost, along.at(0), along.minimum[0], p1, p2_at(std::abs(g - grey.at(px, y))),
                      along_next.at(0), s, n);
      }
      std::swap(along, along_next);
      // From the previous row: diagonal (x − direction), vertical (x), diagonal (x + direction).
      const int offsets[3] = {-direction, 0, direction};
      for (int path = 0; path < 3; ++path) {
        const int px = x + offsets[path];
        PathRow& out_row = current[path];
        if (!has_previous_row || px < 0 || px >= w) {
          out_row.minimum[x] = path_start(cost, out_row.at(x), s, n);
        } else {
          PathRow& in_row = previous[path];
          out_row.minimum[x] = path_step(cost, in_row.at(px), in_row.minimum[px], p1,
                                         p2_at(std::abs(g - grey.at(px, py))), out_row.at(x), s, n);
        }
      }
    }
    for (int path = 0; path < 3; ++path) std::swap(previous[path], current[path]);
  }
}

}  // namespace

AggregatedCost aggregate_sgm(const CostVolume& volume, const GreyImage& grey,
                             const SgmParameters& parameters, int threads) {
  AggregatedCost result = AggregatedCost::zeros_for(volume);
  if (threads >= 2) {
    std::thread upward([&] { aggregate_half(volume, grey, parameters, -1, result.second); });
    aggregate_half(volume, grey, parameters, +1, result.first);
    upward.join();
  } else {
    aggregate_half(volume, grey, parameters, +1, result.first);
    aggregate_half(volume, grey, parameters, -1, result.second);
  }
  return result;
}

}  // namespace stereocast::encoder_internal
