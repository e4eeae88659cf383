// The dense stage's kernels against their plain definitions, and the filling rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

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
  EXPECT_FLOAT_EQ(parabola_offset(5, 5, 5), 0.0f);  // no curvature: no offset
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

// A bar of one colour (columns [left, left + width), rows [top, bottom)) with disparity
// d_bar in front of a random texture with d_back, seen by a left and a right view (a point
// at left column x is at x − d in the right view).
struct BarScene {
  int w, h, left, width, top, bottom, d_bar, d_back;
  std::array<std::uint8_t, 3> bar_colour;
  unsigned seed;
  bool in_bar(int x, int y) const {
    return y >= top && y < bottom && x >= left && x < left + width;
  }
  Image render(int shift_back, int shift_bar) const {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> level(50, 205);
    std::vector<std::array<std::uint8_t, 3>> texture(std::size_t(2 * w) * h);
    for (auto& t : texture)
      t = {std::uint8_t(level(rng)), std::uint8_t(level(rng)), std::uint8_t(level(rng))};
    Image image(w, h, 3);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto& t = texture[std::size_t(y) * 2 * w + x + shift_back];
        for (int c = 0; c < 3; ++c)
          image.at(x, y, c) = in_bar(x + shift_bar, y) ? bar_colour[c] : t[c];
      }
    return image;
  }
  Image left_view() const { return render(0, 0); }
  Image right_view() const { return render(d_back, d_bar); }
  // Both maps with the background's disparity everywhere.
  PairDisparities background_everywhere() const {
    PairDisparities pair{DisparityMap(w, h), DisparityMap(w, h)};
    pair.left.fill(float(d_back));
    pair.right.fill(float(d_back));
    return pair;
  }
  // The bar's rows [from, to) have d_bar in both views, and the columns [x0, x1) of those
  // rows still d_back in the left view.
  void expect_bar_and_background(const PairDisparities& pair, int from, int to, int x0,
                                 int x1) const {
    for (int y = from; y < to; ++y) {
      for (int x = left; x < left + width; ++x) {
        EXPECT_NEAR(pair.left.at(x, y), d_bar, 0.5) << x << "," << y;
        EXPECT_NEAR(pair.right.at(x - d_bar, y), d_bar, 0.5) << x << "," << y;
      }
      for (int x = x0; x < x1; ++x) EXPECT_EQ(pair.left.at(x, y), d_back) << x << "," << y;
    }
  }
};

// An upright bar 3 px thin at disparity 20 before a textured background at disparity 6,
// both maps given the background's disparity everywhere (what a large census window and SGM
// produce for such a bar): the bar's pixels get 20 back in both views, and the background
// away from it keeps 6.
TEST(PhotoConsistencyRepair, AThinBarGivenTheBackgroundsDisparityGetsItsOwn) {
  const BarScene scene{96, 40, 40, 3, 8, 32, 20, 6, {250, 20, 20}, 5};
  const Image left = scene.left_view(), right = scene.right_view();
  PairDisparities pair = scene.background_everywhere();
  EXPECT_GT(repair_photo_inconsistent(pair, left, right, DisparityRange{0, 30}, {}), 0);
  scene.expect_bar_and_background(pair, scene.top + 4, scene.bottom - 4, 60, 80);
}

// A bar like the one above, of which only the top rows were matched (in both views): the rest
// had the background's disparity. The bar is one colour segment, whose reliable rows give it
// its plane; the background keeps its own.
TEST(SegmentPlaneRepair, ASegmentMostlyGivenTheBackgroundsDisparityTakesItsReliablePlane) {
  const BarScene scene{120, 48, 50, 4, 6, 42, 24, 6, {240, 90, 90}, 9};
  const int matched_rows = 8;
  const Image left = scene.left_view(), right = scene.right_view();
  PairDisparities pair = scene.background_everywhere();
  for (int y = scene.top; y < scene.top + matched_rows; ++y)
    for (int x = scene.left; x < scene.left + scene.width; ++x) {
      pair.left.at(x, y) = float(scene.d_bar);
      pair.right.at(x - scene.d_bar, y) = float(scene.d_bar);
    }
  EXPECT_GT(repair_segment_planes(pair, left, right, DisparityRange{0, 40}, {}), 0);
  scene.expect_bar_and_background(pair, scene.top, scene.bottom, 70, 100);
  // The segmentation wraps the images without copying them; they are left as they were.
  EXPECT_TRUE(std::equal(left.data(), left.data() + left.size(), scene.left_view().data()));
  EXPECT_TRUE(std::equal(right.data(), right.data() + right.size(), scene.right_view().data()));
}

// The same bar matched everywhere but in a few rows (too few to make it a segment to repair
// as unreliable): most of the segment lies on one plane, and the rows off it take it back.
TEST(SegmentPlaneRepair, ThePixelsOffASegmentsPlaneTakeItWhenItExplainsThemBetter) {
  const BarScene scene{120, 48, 50, 4, 6, 42, 24, 6, {240, 90, 90}, 9};
  const int wrong_from = 20, wrong_to = 26;
  const Image left = scene.left_view(), right = scene.right_view();
  PairDisparities pair = scene.background_everywhere();
  for (int y = scene.top; y < scene.bottom; ++y)
    for (int x = scene.left; x < scene.left + scene.width; ++x) {
      const bool wrong = y >= wrong_from && y < wrong_to;
      pair.left.at(x, y) = float(wrong ? scene.d_back : scene.d_bar);
      pair.right.at(x - scene.d_bar, y) = float(wrong ? scene.d_back : scene.d_bar);
    }
  SegmentPlaneRepairParameters off_only;
  off_only.unreliable_share = 1.01;  // no segment is repaired as unreliable
  EXPECT_GT(repair_segment_planes(pair, left, right, DisparityRange{0, 40}, off_only), 0);
  scene.expect_bar_and_background(pair, scene.top, scene.bottom, 70, 100);
}

// Degenerate inputs: a single column, a single pixel and a uniform image leave the stage with
// nothing to repair, and it returns without touching the disparities.
TEST(SegmentPlaneRepair, TinyAndUniformImagesAreLeftAlone) {
  for (const auto& [w, h] :
       {std::pair{1, 1}, std::pair{1, 7}, std::pair{2, 1}, std::pair{40, 30}}) {
    Image image(w, h, 3, std::uint8_t(128));
    PairDisparities pair{DisparityMap(w, h), DisparityMap(w, h)};
    pair.left.fill(0.0f);  // at infinity: every match is in the other image
    pair.right.fill(0.0f);
    EXPECT_EQ(repair_segment_planes(pair, image, image, DisparityRange{0, 8}, {}), 0)
        << w << "x" << h;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) EXPECT_EQ(pair.left.at(x, y), 0.0f) << w << "x" << h;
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
