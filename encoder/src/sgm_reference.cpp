// The plain definition of semi-global aggregation (see sgm.h); kept readable, not fast.
#include <algorithm>
#include <cstdlib>
#include <limits>

#include "sgm.h"

namespace stereocast::encoder_internal {

namespace {

int edge_p2(const SgmParameters& parameters, int grey_step) {
  const int scaled = parameters.p2 * parameters.edge_scale / (parameters.edge_scale + grey_step);
  return std::max(parameters.p1 + 1, scaled);
}

// Adds path r = (dx, dy) to `sum`, visiting pixels so that p − r is always visited before p.
void add_path(const CostVolume& volume, const GreyImage& grey, const SgmParameters& parameters,
              int dx, int dy, std::vector<std::uint16_t>& sum) {
  const int w = volume.width, h = volume.height, n = volume.range.count();
  std::vector<int> path(static_cast<std::size_t>(w) * h * n);
  const int y_begin = dy >= 0 ? 0 : h - 1, y_step = dy >= 0 ? 1 : -1;
  const int x_begin = dx >= 0 ? 0 : w - 1, x_step = dx >= 0 ? 1 : -1;
  for (int yi = 0, y = y_begin; yi < h; ++yi, y += y_step) {
    for (int xi = 0, x = x_begin; xi < w; ++xi, x += x_step) {
      const std::uint8_t* cost = volume.at(x, y);
      int* out = &path[(static_cast<std::size_t>(y) * w + x) * n];
      const int px = x - dx, py = y - dy;
      if (px < 0 || px >= w || py < 0 || py >= h) {
        for (int k = 0; k < n; ++k) out[k] = cost[k];
        continue;
      }
      const int* prev = &path[(static_cast<std::size_t>(py) * w + px) * n];
      const int prev_min = *std::min_element(prev, prev + n);
      const int p2 = edge_p2(parameters, std::abs(grey.at(x, y) - grey.at(px, py)));
      for (int k = 0; k < n; ++k) {
        int best = std::min(prev[k], prev_min + p2);
        if (k > 0) best = std::min(best, prev[k - 1] + parameters.p1);
        if (k + 1 < n) best = std::min(best, prev[k + 1] + parameters.p1);
        out[k] = cost[k] + best - prev_min;
      }
    }
  }
  for (std::size_t i = 0; i < path.size(); ++i)
    sum[i] = static_cast<std::uint16_t>(sum[i] + path[i]);
}

}  // namespace

AggregatedCost aggregate_sgm_reference(const CostVolume& volume, const GreyImage& grey,
                                       const SgmParameters& parameters) {
  AggregatedCost result = AggregatedCost::zeros_for(volume);
  // The downward half: from the left, upper left, above, upper right.
  add_path(volume, grey, parameters, 1, 0, result.first);
  add_path(volume, grey, parameters, 1, 1, result.first);
  add_path(volume, grey, parameters, 0, 1, result.first);
  add_path(volume, grey, parameters, -1, 1, result.first);
  // The upward half: from the right, lower right, below, lower left.
  add_path(volume, grey, parameters, -1, 0, result.second);
  add_path(volume, grey, parameters, -1, -1, result.second);
  add_path(volume, grey, parameters, 0, -1, result.second);
  add_path(volume, grey, parameters, 1, -1, result.second);
  return result;
}

}  // namespace stereocast::encoder_internal
