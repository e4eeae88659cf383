// The encoder's fast kernels against their plain reference twins: equal, sample for sample;
// the dense stage's row loops (dense_rows.h) at every CPU level this machine can run against
// their baseline copies.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "../support/cpu_levels.h"
#include "band_refinement.h"
#include "census_cost.h"
#include "dense_rows.h"
#include "edge_aware_smoothing.h"
#include "photo_consistency_repair.h"

namespace stereocast::encoder_internal {
namespace {

GreyImage random_grey(int w, int h, std::uint32_t seed, int levels) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> level(0, levels - 1);
  GreyImage grey(w, h);
  for (std::size_t i = 0; i < grey.size(); ++i)
    grey.data()[i] = static_cast<std::uint8_t>(level(rng) * (255 / std::max(1, levels - 1)));
  return grey;
}

TEST(FastCensus, EqualsTheReference) {
  // Widths at and around the 9-wide window, where the fast interior is empty or tiny; few
  // grey levels give ties with the centre, which must count as "not darker".
  for (const auto& [w, h] : {std::pair{1, 1}, {8, 5}, {9, 7}, {10, 3}, {37, 23}, {160, 90}})
    for (int levels : {2, 7, 256}) {
      const GreyImage grey = random_grey(w, h, std::uint32_t(w * 131 + h + levels), levels);
      for (int threads : {1, 3}) {
        const CensusImage fast = census_transform(grey, threads);
        const CensusImage reference = census_transform_reference(grey, threads);
        ASSERT_EQ(std::memcmp(fast.data(), reference.data(), fast.size() * sizeof(std::uint64_t)),
                  0)
            << w << "x" << h << " levels " << levels;
      }
    }
}

TEST(FastWeightedMedian, EqualsTheReference) {
  std::mt19937 rng(11);
  for (const auto& [w, h] : {std::pair{5, 4}, {64, 48}, {131, 77}})
    for (int radius : {1, 3, 7})
      for (double target_share : {0.05, 0.3, 0.9}) {
        Image guide(w, h, 3);
        for (std::size_t i = 0; i < guide.size(); ++i)
          guide.data()[i] = static_cast<std::uint8_t>(rng() % 256);
        DisparityMap disparity(w, h);
        Mask targets(w, h);
        std::uniform_real_distribution<double> unit(0, 1);
        for (std::size_t i = 0; i < disparity.size(); ++i) {
          // Quarter-pixel values on both sides of 0, and −0 beside +0: many equal values, so
          // ties in the ordering are exercised.
          const int k = int(rng() % 41);
          disparity.data()[i] = k == 40 ? -0.0f : static_cast<float>(k) * 0.25f - 5.0f;
          targets.data()[i] = unit(rng) < target_share ? 1 : 0;
        }
        WeightedMedianParameters parameters;
        parameters.radius = radius;
        DisparityMap fast = disparity, reference = disparity;
        weighted_median_at(fast, targets, guide, parameters, 2);
        weighted_median_at_reference(reference, targets, guide, parameters, 1);
        ASSERT_EQ(fast, reference) << w << "x" << h << " r " << radius << " share " << target_share;
      }
}

TEST(FastBandRefinement, EqualsTheReference) {
  std::mt19937 rng(5);
  for (const auto& [w, h] : {std::pair{3, 2}, {40, 30}, {123, 61}}) {
    const CensusImage a = census_transform(random_grey(w, h, 1, 256), 1);
    const CensusImage b = census_transform(random_grey(w, h, 2, 256), 1);
    DisparityMap prior(w, h);
    for (std::size_t i = 0; i < prior.size(); ++i)
      prior.data()[i] = static_cast<float>(rng() % 200) * 0.1f - 2.0f;  // some leave the image
    for (float sign : {-1.0f, 1.0f})
      for (int band : {1, 2})
        for (int window : {0, 2}) {
          const DisparityMap fast = refine_in_band(a, b, prior, sign, band, window, 3);
          const DisparityMap reference =
              refine_in_band_reference(a, b, prior, sign, band, window, 1);
          ASSERT_EQ(fast, reference)
              << w << "x" << h << " sign " << sign << " band " << band << " window " << window;
        }
  }
}

// The bilateral mean smooths sub-pixel noise on a surface and never mixes across a step.
TEST(BilateralMean, SmoothsNoiseAndKeepsSteps) {
  const int w = 40, h = 20;
  DisparityMap d(w, h);
  Image guide(w, h, 3);
  std::mt19937 random(3);
  std::uniform_real_distribution<float> noise(-0.3f, 0.3f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      d.at(x, y) = (x < w / 2 ? 5.0f : 20.0f) + noise(random);
      for (int c = 0; c < 3; ++c) guide.at(x, y, c) = x < w / 2 ? 40 : 200;
    }
  Mask all(w, h);
  all.fill(1);
  WeightedMedianParameters weights;
  weights.radius = 3;
  weights.spatial_sigma = 2;
  bilateral_mean_refine(d, all, guide, weights, 2.0f, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      EXPECT_NEAR(d.at(x, y), x < w / 2 ? 5.0f : 20.0f, 0.2f) << x << "," << y;
}

TEST(FastBilateralMean, EqualsTheReference) {
  std::mt19937 rng(9);
  for (const auto& [w, h] : {std::pair{1, 1}, {3, 2}, {40, 30}, {123, 61}})
    for (int radius : {1, 2, 3}) {
      DisparityMap d(w, h);
      Image guide(w, h, 3);
      Mask targets(w, h);
      for (std::size_t i = 0; i < d.size(); ++i) {
        d.data()[i] = static_cast<float>(rng() % 400) * 0.05f - 3.0f;  // steps and noise
        targets.data()[i] = rng() % 4 != 0;
      }
      for (std::size_t i = 0; i < guide.size(); ++i)
        guide.data()[i] = static_cast<std::uint8_t>(rng() % 256);
      WeightedMedianParameters weights;
      weights.radius = radius;
      DisparityMap fast = d, reference = d;
      bilateral_mean_refine(fast, targets, guide, weights, 2.0f, 3);
      bilateral_mean_refine_reference(reference, targets, guide, weights, 2.0f, 1);
      ASSERT_EQ(fast, reference) << w << "x" << h << " r " << radius;
    }
}

// The repair's row-cached adaptive-support costs against the definition, window by window:
// both views, every column (windows cut by either image's border) and disparities whose
// match leaves the other image, colours spanning the truncation.
TEST(SupportCosts, EqualTheDefinition) {
  std::mt19937 rng(31);
  for (const auto& [w, h] : {std::pair{6, 3}, {41, 17}})
    for (int radius : {1, 4}) {
      Image left(w, h, 3), right(w, h, 3);
      for (Image* image : {&left, &right})
        for (std::size_t i = 0; i < image->size(); ++i)
          image->data()[i] =
              static_cast<std::uint8_t>(rng() % 4 == 0 ? rng() % 256 : 100 + rng() % 20);
      PairDisparities pair{DisparityMap(w, h), DisparityMap(w, h)};
      PhotoConsistencyRepairParameters p;
      p.radius = radius;
      for (const StereoSide& side : {left_side(pair, left, right), right_side(pair, left, right)}) {
        SupportCosts costs(side, p);
        for (int y = 0; y < h; ++y) {
          costs.start_row(y);
          for (int x = 0; x < w; ++x) {
            costs.centre_on(x);
            for (int d = -2; d <= w / 2; ++d) {
              const double want = adaptive_support_cost(side, x, y, d, p), got = costs.cost(d);
              ASSERT_TRUE(want == got || (std::isinf(want) && std::isinf(got)))
                  << w << "x" << h << " r " << radius << " (" << x << ", " << y << ") d " << d
                  << ": " << got << " against " << want;
            }
          }
        }
      }
    }
}

class DenseRows : public ::testing::TestWithParam<CpuLevel> {
 protected:
  void SetUp() override { force_cpu_level(GetParam()); }
  void TearDown() override { force_cpu_level(std::nullopt); }
};

// Rows of every length from 1, colours across the whole table, disparities on both sides of
// `within`.
TEST_P(DenseRows, BilateralOffsetRowsAreTheBaselineBits) {
  std::mt19937 rng(23);
  std::vector<float> colour_weight(766);
  for (int s = 0; s <= 765; ++s) colour_weight[s] = std::exp(-float(s) / 36.0f);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + (trial < 40 ? trial : int(rng() % 900));
    std::vector<float> d(n), nd(n);
    std::vector<std::uint8_t> c[3], q[3];
    for (int k = 0; k < 3; ++k) c[k].resize(n), q[k].resize(n);
    for (int x = 0; x < n; ++x) {
      d[x] = static_cast<float>(rng() % 1000) * 0.01f;
      nd[x] = d[x] + static_cast<float>(int(rng() % 600) - 300) * 0.01f;
      for (int k = 0; k < 3; ++k) c[k][x] = std::uint8_t(rng()), q[k][x] = std::uint8_t(rng());
    }
    std::vector<double> want_sum(n, 1.5), want_total(n, 0.25), got_sum = want_sum,
                                                               got_total = want_total;
    const float spatial = 0.3f + 0.001f * float(trial);
    plain_dense_row_kernels().bilateral_offset_row(
        d.data(), nd.data(), c[0].data(), c[1].data(), c[2].data(), q[0].data(), q[1].data(),
        q[2].data(), colour_weight.data(), spatial, 2.0f, n, want_sum.data(), want_total.data());
    dense_row_kernels().bilateral_offset_row(
        d.data(), nd.data(), c[0].data(), c[1].data(), c[2].data(), q[0].data(), q[1].data(),
        q[2].data(), colour_weight.data(), spatial, 2.0f, n, got_sum.data(), got_total.data());
    ASSERT_EQ(got_sum, want_sum) << "n " << n;
    ASSERT_EQ(got_total, want_total) << "n " << n;
  }
}

// Codes with every bit pattern density (0 to 62 bits apart), rows of every length from 1,
// disparity ranges and band offsets that leave the row on both sides.
TEST_P(DenseRows, CensusRowsAreTheBaselineBits) {
  std::mt19937_64 rng(17);
  const auto codes = [&](int n) {
    std::vector<std::uint64_t> c(static_cast<std::size_t>(n));
    for (std::uint64_t& v : c) v = (rng() & rng()) >> (rng() % 3);  // sparse and dense codes
    return c;
  };
  const DenseRowKernels& fast = dense_row_kernels();
  const DenseRowKernels& plain = plain_dense_row_kernels();
  for (int trial = 0; trial < 300; ++trial) {
    const int w = 1 + (trial < 40 ? trial : int(rng() % 700));
    const auto a = codes(w), b = codes(w);
    const int min = int(rng() % 40) - 20, count = 1 + int(rng() % 70);
    std::vector<std::uint8_t> want(static_cast<std::size_t>(w) * count), got(want.size(), 0xAA);
    plain.volume_row(a.data(), b.data(), w, min, count, want.data());
    fast.volume_row(a.data(), b.data(), w, min, count, got.data());
    ASSERT_EQ(got, want) << "volume row, w " << w << " min " << min << " count " << count;
    std::vector<int> base(static_cast<std::size_t>(w));
    for (int& d : base) d = int(rng() % 300) - 100;
    for (int step : {-1, 1})
      for (int k : {-2, 0, 3}) {
        std::vector<std::uint8_t> band_want(static_cast<std::size_t>(w)),
            band_got(band_want.size(), 0xAA);
        plain.band_row(a.data(), b.data(), base.data(), step, k, w, band_want.data());
        fast.band_row(a.data(), b.data(), base.data(), step, k, w, band_got.data());
        ASSERT_EQ(band_got, band_want) << "band row, w " << w << " step " << step << " k " << k;
      }
  }
}

INSTANTIATE_TEST_SUITE_P(CpuLevels, DenseRows, ::testing::ValuesIn(test::levels_of_this_cpu()),
                         test::level_test_name);

}  // namespace
}  // namespace stereocast::encoder_internal
