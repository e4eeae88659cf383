// The matching cost: census transform (9x7 window, 62 bits) and its Hamming distance.
// Census compares each pixel with its neighbours only by order, so it is unaffected by the
// gain and bias differences real camera pairs have.
#pragma once

#include <cstdint>
#include <vector>

#include "disparity_types.h"

namespace stereocast::encoder_internal {

using CensusImage = Plane<std::uint64_t>;

// Bit i is set where neighbour i of the 9x7 window (centre excluded, rows top to bottom)
// is darker than the centre; the window is clamped at the image border.
CensusImage census_transform(const GreyImage& grey, int threads);
// The definition, one pixel at a time with every neighbour clamped: census_transform runs
// the interior one neighbour at a time over a whole row instead (a loop the compiler
// vectorizes, four times faster at 1080p); the tests compare the two (equal).
CensusImage census_transform_reference(const GreyImage& grey, int threads);

// Hamming distance of two census codes: 0..62.
inline std::uint8_t census_distance(std::uint64_t a, std::uint64_t b) {
  return static_cast<std::uint8_t>(__builtin_popcountll(a ^ b));
}

// A cost volume for the left view: cost[(y·width + x)·count + (d − range.min)] is the census
// distance between left (x, y) and right (x − d, y); kOutsideCost where x − d leaves the
// right image (no evidence either way, so aggregation decides).
struct CostVolume {
  int width = 0, height = 0;
  DisparityRange range;
  std::vector<std::uint8_t> cost;
  const std::uint8_t* at(int x, int y) const {
    return cost.data() + (static_cast<std::size_t>(y) * width + x) * range.count();
  }
};

inline constexpr std::uint8_t kOutsideCost = 24;

CostVolume census_cost_volume(const CensusImage& left, const CensusImage& right,
                              DisparityRange range, int threads);

// RGB to grey (Rec. 601 weights, rounded).
GreyImage to_grey(const Image& rgb);

}  // namespace stereocast::encoder_internal
