#include "band_refinement.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "disparity_selection.h"
#include "parallel_rows.h"

namespace stereocast::encoder_internal {

DisparityMap upsample_twice(const DisparityMap& coarse, int width, int height) {
  DisparityMap fine(width, height);
  const int cw = coarse.width(), ch = coarse.height();
  for (int y = 0; y < height; ++y) {
    const float cy = std::clamp((static_cast<float>(y) - 0.5f) / 2.0f, 0.0f, float(ch - 1));
    const int y0 = std::min(static_cast<int>(cy), ch - 1), y1 = std::min(y0 + 1, ch - 1);
    const float fy = cy - static_cast<float>(y0);
    for (int x = 0; x < width; ++x) {
      const float cx = std::clamp((static_cast<float>(x) - 0.5f) / 2.0f, 0.0f, float(cw - 1));
      const int x0 = std::min(static_cast<int>(cx), cw - 1), x1 = std::min(x0 + 1, cw - 1);
      const float fx = cx - static_cast<float>(x0);
      const float top = coarse.at(x0, y0) * (1 - fx) + coarse.at(x1, y0) * fx;
      const float bottom = coarse.at(x0, y1) * (1 - fx) + coarse.at(x1, y1) * fx;
      fine.at(x, y) = 2.0f * (top * (1 - fy) + bottom * fy);
    }
  }
  return fine;
}

namespace {

// Census distance of each pixel at offset k from its own rounded prior (kOutsideCost when
// the match leaves the other image), then box-summed along rows; one plane per k.
std::vector<Plane<std::uint16_t>> band_costs(const CensusImage& self, const CensusImage& other,
                                             const Plane<int>& base, float sign, int band,
                                             int window, int threads) {
  const int w = self.width(), h = self.height();
  std::vector<Plane<std::uint16_t>> costs;
  for (int k = -band; k <= band; ++k) {
    Plane<std::uint16_t> plane(w, h);
    parallel_rows(threads, h, [&](int y) {
      std::vector<int> raw(w);
      for (int x = 0; x < w; ++x) {
        const int xo = x + static_cast<int>(sign) * (base.at(x, y) + k);
        raw[x] = (xo >= 0 && xo < w) ? census_distance(self.at(x, y), other.at(xo, y))
                                     : kOutsideCost;
      }
      for (int x = 0; x < w; ++x) {
        int total = 0;
        for (int q = std::max(0, x - window); q <= std::min(w - 1, x + window); ++q)
          total += raw[q];
        plane.at(x, y) = static_cast<std::uint16_t>(total);
      }
    });
    costs.push_back(std::move(plane));
  }
  return costs;
}

}  // namespace

DisparityMap refine_in_band(const CensusImage& self, const CensusImage& other,
                            const DisparityMap& prior, float sign, int band, int window,
                            int threads) {
  const int w = self.width(), h = self.height();
  Plane<int> base(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) base.at(x, y) = static_cast<int>(std::lround(prior.at(x, y)));
  const auto costs = band_costs(self, other, base, sign, band, window, threads);
  const int n = 2 * band + 1;
  DisparityMap refined(w, h);
  parallel_rows(threads, h, [&](int y) {
    std::vector<int> column(n);
    for (int x = 0; x < w; ++x) {
      // The vertical half of the box sum.
      for (int k = 0; k < n; ++k) {
        int total = 0;
        for (int q = std::max(0, y - window); q <= std::min(h - 1, y + window); ++q)
          total += costs[k].at(x, q);
        column[k] = total;
      }
      const int best = static_cast<int>(std::min_element(column.begin(), column.end()) -
                                        column.begin());
      float offset = 0.0f;
      if (best > 0 && best + 1 < n)
        offset = parabola_offset(column[best - 1], column[best], column[best + 1]);
      refined.at(x, y) = static_cast<float>(base.at(x, y) + best - band) + offset;
    }
  });
  return refined;
}

}  // namespace stereocast::encoder_internal
