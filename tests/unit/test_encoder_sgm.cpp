// The dense stage's kernels against their plain definitions, and the filling rule.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>
#include <random>

#include "disparity_selection.h"
#include "photo_consistency_repair.h"
#include "segment_plane_repair.h"
#include "sgm.h"
#include "stereocast/encoder.h"

namespace stereocast::encoder_internal {
namespace {

CostVolume random_volume(int w, int h, DisparityRange range, std::mt19937& rng) {
  CostVolume v;
  v.width = w;
  v.height = h;
  v.range = range;
  v.cost.resize(static_cast<std::size_t>(w) * h * range.count());
  // Biased to the edges of the census range: 0 and 62 are where saturation would show.
  std::uniform_int_distribution<int> any(0, 62), coin(0, 3);
  for (auto& c : v.cost) {
    const int pick = coin(rng);
    c = static_cast<std::uint8_t>(pick == 0 ? 0 : (pick == 1 ? 62 : any(rng)));
  }
  return v;
}

GreyImage random_grey(int w, int h, std::mt19937& rng) {
  GreyImage g(w, h);
  std::uniform_int_distribution<int> level(0, 255);
  for (std::size_t i = 0; i < g.size(); ++i) g.data()[i] = static_cast<std::uint8_t>(level(rng));
  return g;
}

TEST(Sgm, ProductionAggregationEqualsTheDefinition) {
  std::mt19937 rng(11);
  const std::pair<int, int> sizes[] = {{1, 1}, {1, 9}, {9, 1}, {37, 23}, {16, 40}};
  for (const auto& [w, h] : sizes) {
    for (const DisparityRange range : {DisparityRange{0, 0}, DisparityRange{-3, 13}}) {
      const CostVolume volume = random_volume(w, h, range, rng);
      const GreyImage grey = random_grey(w, h, rng);
      const SgmParameters parameters;
      const AggregatedCost reference = aggregate_sgm_reference(volume, grey, parameters);
      for (int threads : {1, 2}) {
        const AggregatedCost fast = aggregate_sgm(volume, grey, parameters, threads);
        EXPECT_EQ(fast.first, reference.first) << w << "x" << h << " threads " << threads;
        EXPECT_EQ(fast.second, reference.second) << w << "x" << h << " threads " << threads;
      }
    }
  }
}

TEST(Sgm, SelectsTheMinimumWithASubPixelParabola) {
  EXPECT_FLOAT_EQ(parabola_offset(10, 5, 10), 0.0f);
  EXPECT_FLOAT_EQ(parabola_offset(10, 5, 5), 0.5f);  // flat between k and k+1
  EXPECT_FLOAT_EQ(parabola_offset(9, 5, 7), 1.0f / 6.0f);
  EXPECT_FLOAT_EQ(parabola_offset(5, 5, 5), 0.0f);   // no curvature: no offset
}

TEST(Sgm, LeftRightCheckKeepsOnlyMutualDisparities) {
  PairDisparities pair{DisparityMap(8, 1, 1, 2.0f), DisparityMap(8, 1, 1, 2.0f)};
  pair.right.at(2, 0) = 4.0f;  // left x = 4 sees right x = 2, which disagrees
  const long invalidated = left_right_check(pair, 1.0f);
  EXPECT_TRUE(std::isnan(pair.left.at(4, 0)));
  EXPECT_TRUE(std::isnan(pair.right.at(2, 0)));
  // Left x = 0, 1 match outside the right image, right x = 6, 7 outside the left one:
  // nothing can refute them, they stay.
  EXPECT_FLOAT_EQ(pair.left.at(0, 0), 2.0f);
  EXPECT_FLOAT_EQ(pair.right.at(7, 0), 2.0f);
  EXPECT_EQ(invalidated, 2);
  EXPECT_FLOAT_EQ(pair.left.at(5, 0), 2.0f);
}

// An upright bar 3 px thin at disparity 20 before a textured background at disparity 6,
// both maps given the background's disparity everywhere (what a large census window and SGM
// produce for such a bar): the bar's pixels get 20 back in both views, and the background
// away from it keeps 6.
TEST(PhotoConsistencyRepair, AThinBarGivenTheBackgroundsDisparityGetsItsOwn) {
  const int w = 96, h = 40, bar_left = 40, bar_width = 3, bar_top = 8, bar_bottom = 32;
  const int d_bar = 20, d_back = 6;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> level(60, 200);
  std::vector<std::array<std::uint8_t, 3>> texture(std::size_t(2 * w) * h);
  for (auto& t : texture) t = {std::uint8_t(level(rng)), std::uint8_t(level(rng)), std::uint8_t(level(rng))};
  const auto in_bar = [&](int x, int y) {
    return y >= bar_top && y < bar_bottom && x >= bar_left && x < bar_left + bar_width;
  };
  // A point at left column x is at x − d in the right view.
  const auto render = [&](int shift_back, int shift_bar) {
    Image image(w, h, 3);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto& t = texture[std::size_t(y) * 2 * w + x + shift_back];
        for (int c = 0; c < 3; ++c)
          image.at(x, y, c) = in_bar(x + shift_bar, y) ? std::uint8_t(c == 0 ? 250 : 20) : t[c];
      }
    return image;
  };
  const Image left = render(0, 0), right = render(d_back, d_bar);
  PairDisparities pair{DisparityMap(w, h), DisparityMap(w, h)};
  pair.left.fill(float(d_back));
  pair.right.fill(float(d_back));
  EXPECT_GT(repair_photo_inconsistent(pair, left, right, DisparityRange{0, 30}, {}), 0);
  for (int y = bar_top + 4; y < bar_bottom - 4; ++y) {
    for (int x = bar_left; x < bar_left + bar_width; ++x) {
      EXPECT_NEAR(pair.left.at(x, y), d_bar, 0.5) << x << "," << y;
      EXPECT_NEAR(pair.right.at(x - d_bar, y), d_bar, 0.5) << x << "," << y;
    }
    for (int x = 60; x < 80; ++x) EXPECT_EQ(pair.left.at(x, y), d_back) << x << "," << y;
  }
}

// A uniformly coloured bar in front of a textured background, of which only the top rows
// were matched (in both views): the rest had the background's disparity. The bar is one
// colour segment, whose reliable rows give it its plane; the background keeps its own.
TEST(SegmentPlaneRepair, ASegmentMostlyGivenTheBackgroundsDisparityTakesItsReliablePlane) {
  const int w = 120, h = 48, bar_left = 50, bar_width = 4, bar_top = 6, bar_bottom = 42, matched_rows = 8;
  const int d_bar = 24, d_back = 6;
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> level(40, 210);
  std::vector<std::array<std::uint8_t, 3>> texture(std::size_t(2 * w) * h);
  for (auto& t : texture) t = {std::uint8_t(level(rng)), std::uint8_t(level(rng)), std::uint8_t(level(rng))};
  const auto in_bar = [&](int x, int y) {
    return y >= bar_top && y < bar_bottom && x >= bar_left && x < bar_left + bar_width;
  };
  const auto render = [&](int shift_back, int shift_bar) {
    Image image(w, h, 3);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto& t = texture[std::size_t(y) * 2 * w + x + shift_back];
        for (int c = 0; c < 3; ++c)
          image.at(x, y, c) = in_bar(x + shift_bar, y) ? std::uint8_t(c == 0 ? 240 : 90) : t[c];
      }
    return image;
  };
  const Image left = render(0, 0), right = render(d_back, d_bar);
  PairDisparities pair{DisparityMap(w, h), DisparityMap(w, h)};
  pair.left.fill(float(d_back));
  pair.right.fill(float(d_back));
  for (int y = bar_top; y < bar_top + matched_rows; ++y)
    for (int x = bar_left; x < bar_left + bar_width; ++x) {
      pair.left.at(x, y) = float(d_bar);
      pair.right.at(x - d_bar, y) = float(d_bar);
    }
  EXPECT_GT(repair_segment_planes(pair, left, right, DisparityRange{0, 40}, {}), 0);
  for (int y = bar_top; y < bar_bottom; ++y) {
    for (int x = bar_left; x < bar_left + bar_width; ++x) {
      EXPECT_NEAR(pair.left.at(x, y), d_bar, 0.5) << x << "," << y;
      EXPECT_NEAR(pair.right.at(x - d_bar, y), d_bar, 0.5) << x << "," << y;
    }
    for (int x = 70; x < 100; ++x) EXPECT_EQ(pair.left.at(x, y), d_back) << x << "," << y;
  }
}

TEST(BackgroundFill, HolesTakeTheFartherSide) {
  const float n = kUnknownDelta;
  DeltaMap delta(7, 2, 1, n);
  const float row0[7] = {n, 0.5f, n, n, 0.2f, n, n};
  for (int x = 0; x < 7; ++x) delta.at(x, 0) = row0[x];
  ASSERT_TRUE(fill_unknown_from_background(delta));
  const float expected[7] = {0.5f, 0.5f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f};
  for (int x = 0; x < 7; ++x) {
    EXPECT_FLOAT_EQ(delta.at(x, 0), expected[x]) << x;
    EXPECT_FLOAT_EQ(delta.at(x, 1), expected[x]) << "an empty row takes its column's value";
  }
  DeltaMap empty(3, 3, 1, n);
  EXPECT_FALSE(fill_unknown_from_background(empty));
}

}  // namespace
}  // namespace stereocast::encoder_internal
