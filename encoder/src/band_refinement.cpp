#include "band_refinement.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "dense_rows.h"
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
        raw[x] =
            (xo >= 0 && xo < w) ? census_distance(self.at(x, y), other.at(xo, y)) : kOutsideCost;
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

Plane<int> rounded(const DisparityMap& prior) {
  Plane<int> base(prior.width(), prior.height());
  for (std::size_t i = 0; i < base.size(); ++i)
    base.data()[i] = static_cast<int>(std::lround(prior.data()[i]));
  return base;
}

}  // namespace

DisparityMap refine_in_band_reference(const CensusImage& self, const CensusImage& other,
                                      const DisparityMap& prior, float sign, int band, int window,
                                      int threads) {
  const int w = self.width(), h = self.height();
  const Plane<int> base = rounded(prior);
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
      const int best =
          static_cast<int>(std::min_element(column.begin(), column.end()) - column.begin());
      float offset = 0.0f;
      if (best > 0 && best + 1 < n)
        offset = parabola_offset(column[best - 1], column[best], column[best + 1]);
      refined.at(x, y) = static_cast<float>(base.at(x, y) + best - band) + offset;
    }
  });
  return refined;
}

DisparityMap refine_in_band(const CensusImage& self, const CensusImage& other,
                            const DisparityMap& prior, float sign, int band, int window,
                            int threads) {
  const int w = self.width(), h = self.height(), n = 2 * band + 1, span = 2 * window + 1;
  const int step = static_cast<int>(sign);
  const DenseRowKernels& kernels = dense_row_kernels();
  DisparityMap refined(w, h);
  // Each chunk of rows keeps the row box sums of the 2·window + 1 rows its current row needs
  // (row q in slot q mod span, one plane of w per offset k): every cost row is computed once
  // per chunk (the window's rows at a chunk's border twice), and nothing the size of the
  // image is allocated beside the output (fresh planes cost more than the search here).
  parallel_chunks(threads, h, [&](int begin, int end) {
    std::vector<std::uint16_t> ring(static_cast<std::size_t>(span) * n * w);
    std::vector<int> base(w), prefix(w + 1), column(static_cast<std::size_t>(n) * w);
    std::vector<std::uint8_t> raw(w);
    const auto round_prior = [&](int y) {
      const float* p = prior.row(y);
      for (int x = 0; x < w; ++x) base[x] = static_cast<int>(std::lround(p[x]));
    };
    int next = std::max(0, begin - window);  // the first row not yet in the ring
    for (int y = begin; y < end; ++y) {
      const int q0 = std::max(0, y - window), q1 = std::min(h - 1, y + window);
      for (; next <= q1; ++next) {
        round_prior(next);
        std::uint16_t* slot = ring.data() + static_cast<std::size_t>(next % span) * n * w;
        for (int k = 0; k < n; ++k) {
          kernels.band_row(self.row(next), other.row(next), base.data(), step, k - band, w,
                           raw.data());
          for (int x = 0; x < w; ++x) prefix[x + 1] = prefix[x] + raw[x];
          std::uint16_t* out = slot + static_cast<std::size_t>(k) * w;
          for (int x = 0; x < w; ++x)
            out[x] = static_cast<std::uint16_t>(prefix[std::min(w - 1, x + window) + 1] -
                                                prefix[std::max(0, x - window)]);
        }
      }
      // The vertical half of the box sum.
      std::fill(column.begin(), column.end(), 0);
      for (int q = q0; q <= q1; ++q) {
        const std::uint16_t* slot = ring.data() + static_cast<std::size_t>(q % span) * n * w;
        for (std::size_t i = 0; i < column.size(); ++i) column[i] += slot[i];
      }
      round_prior(y);
      float* out = refined.row(y);
      for (int x = 0; x < w; ++x) {
        const int* c = column.data() + x;
        int best = 0;  // the first minimum, as std::min_element
        for (int k = 1; k < n; ++k)
          if (c[k * w] < c[best * w]) best = k;
        float offset = 0.0f;
        if (best > 0 && best + 1 < n)
          offset = parabola_offset(c[(best - 1) * w], c[best * w], c[(best + 1) * w]);
        out[x] = static_cast<float>(base[x] + best - band) + offset;
      }
    }
  });
  return refined;
}

}  // namespace stereocast::encoder_internal
