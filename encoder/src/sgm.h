// Semi-global aggregation (Hirschmüller 2008) of a census cost volume along 8 paths:
//
//   L_r(p, d) = C(p, d) + min(L_r(p−r, d), L_r(p−r, d±1) + P1, min_k L_r(p−r, k) + P2(p))
//               − min_k L_r(p−r, k)
//
// summed over r into S(p, d). P2 shrinks where the grey level changes between p − r and p,
// so disparity jumps are cheaper across image edges than inside a surface. Every value is
// an exact integer, so any evaluation order gives the same S.
#pragma once

#include <cstdint>
#include <vector>

#include "census_cost.h"

namespace stereocast::encoder_internal {

struct SgmParameters {
  int p1 = 8;
  int p2 = 160;
  // P2(p) = max(p1 + 1, p2 · edge_scale / (edge_scale + |I(p) − I(p − r)|)).
  int edge_scale = 24;
};

// S(x, y, k) for candidate disparity range.min + k, the sum over the 8 paths. Stored as two
// halves (the 4 paths that run down the image and the 4 that run up) so that the two
// can be computed concurrently; S = first + second.
struct AggregatedCost {
  int width = 0, height = 0;
  DisparityRange range;
  std::vector<std::uint16_t> first, second;
  // Zero sums over `volume`'s size and range, for the paths to add into.
  static AggregatedCost zeros_for(const CostVolume& volume) {
    AggregatedCost sums;
    sums.width = volume.width;
    sums.height = volume.height;
    sums.range = volume.range;
    sums.first.assign(volume.cost.size(), 0);
    sums.second.assign(volume.cost.size(), 0);
    return sums;
  }
  std::size_t offset(int x, int y) const {
    return (static_cast<std::size_t>(y) * width + x) * range.count();
  }
  int at(int x, int y, int k) const {
    const std::size_t i = offset(x, y) + k;
    return first[i] + second[i];
  }
};

// The production aggregation: two passes of 4 paths each, on up to 2 threads.
AggregatedCost aggregate_sgm(const CostVolume& volume, const GreyImage& grey,
                             const SgmParameters& parameters, int threads);

// The definition: each of the 8 paths on its own, one pixel and one disparity at a time,
// with explicit boundary cases. Slow; the tests compare aggregate_sgm with it (equal).
AggregatedCost aggregate_sgm_reference(const CostVolume& volume, const GreyImage& grey,
                                       const SgmParameters& parameters);

}  // namespace stereocast::encoder_internal
