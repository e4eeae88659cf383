// The residual hole filling's two rules (HoleFill) on small hand-made warps.
#include <gtest/gtest.h>

#include <set>

#include "stereocast/composite.h"

namespace stereocast {
namespace {

constexpr float kFar = 0.1f, kNear = 1.0f;
constexpr std::uint8_t kForeground = 200;
constexpr HoleFill kAllRules[] = {HoleFill::kNearestBackground, HoleFill::kBackgroundReflection,
                                  HoleFill::kPeriodicExtension};

// Vertical stripes of period 4 (30, 30, 220, 220, ...), the background's texture.
std::uint8_t stripe(int x) { return (x / 2) % 2 ? 220 : 30; }

// A W x 4 warp: background stripes at x < hole_begin, a hole of the full height over
// [hole_begin, hole_end), foreground of one colour from hole_end on (the occluder whose
// motion uncovered the hole). Columns before `background_begin` are foreground too.
WarpedImage disocclusion(int W, int background_begin, int hole_begin, int hole_end) {
  WarpedImage image;
  image.reset(W, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < W; ++x) {
      const bool hole = x >= hole_begin && x < hole_end;
      const bool background = x >= background_begin && x < hole_begin;
      image.holes.at(x, y) = hole ? 1 : 0;
      if (hole) continue;
      image.delta.at(x, y) = background ? kFar : kNear;
      for (int c = 0; c < 3; ++c) image.colour.at(x, y, c) = background ? stripe(x) : kForeground;
    }
  return image;
}

TEST(HoleFill, ReflectionContinuesStripesWhereTheNearestRuleSmearsOneColour) {
  WarpedImage nearest = disocclusion(32, 0, 10, 18), reflected = nearest;
  fill_holes_from_background(nearest, HoleFill::kNearestBackground);
  fill_holes_from_background(reflected, HoleFill::kBackgroundReflection);
  std::set<int> nearest_colours, reflected_colours;
  for (int y = 0; y < 4; ++y)
    for (int x = 10; x < 18; ++x) {
      nearest_colours.insert(nearest.colour.at(x, y));
      reflected_colours.insert(reflected.colour.at(x, y));
      // Mirrored about the hole's edge (between x = 9 and 10): x takes 19 - x.
      EXPECT_EQ(reflected.colour.at(x, y), stripe(19 - x)) << x << ", " << y;
      EXPECT_FLOAT_EQ(reflected.delta.at(x, y), kFar);
    }
  EXPECT_EQ(nearest_colours, std::set<int>{stripe(9)}) << "one colour along the rows";
  EXPECT_EQ(reflected_colours, (std::set<int>{30, 220})) << "stripes, both phases";
}

TEST(HoleFill, PeriodicExtensionContinuesStripesInPhase) {
  WarpedImage image = disocclusion(32, 0, 10, 18);
  fill_holes_from_background(image, HoleFill::kPeriodicExtension);
  for (int y = 0; y < 4; ++y)
    for (int x = 10; x < 18; ++x) {
      EXPECT_EQ(image.colour.at(x, y), stripe(x)) << x << ", " << y;  // as if never occluded
      EXPECT_FLOAT_EQ(image.delta.at(x, y), kFar);
    }
}

TEST(HoleFill, PeriodicExtensionOfAnAperiodicBackgroundIsTheNearestRule) {
  WarpedImage periodic = disocclusion(32, 0, 10, 18);
  for (int y = 0; y < 4; ++y)  // a ramp: no period
    for (int x = 0; x < 10; ++x)
      for (int c = 0; c < 3; ++c) periodic.colour.at(x, y, c) = std::uint8_t(20 * x);
  WarpedImage nearest = periodic;
  fill_holes_from_background(periodic, HoleFill::kPeriodicExtension);
  fill_holes_from_background(nearest, HoleFill::kNearestBackground);
  EXPECT_EQ(periodic.colour, nearest.colour);
}

TEST(HoleFill, NoRuleTakesTheForeground) {
  // Background only at x = 3..5, foreground on both sides of it and the hole.
  for (const HoleFill rule : kAllRules) {
    WarpedImage image = disocclusion(24, 3, 6, 14);
    fill_holes_from_background(image, rule);
    for (int y = 0; y < 4; ++y)
      for (int x = 6; x < 14; ++x) EXPECT_NE(image.colour.at(x, y), kForeground) << x << ", " << y;
  }
}

TEST(HoleFill, ReflectionPastTheBackgroundFallsBackToTheNearestRule) {
  // Background only at x = 3..5: deeper than 3 px into the hole the mirror would reach the
  // foreground at x < 3, so those pixels take the edge's colour (the nearest rule).
  WarpedImage image = disocclusion(24, 3, 6, 14);
  fill_holes_from_background(image, HoleFill::kBackgroundReflection);
  for (int y = 0; y < 4; ++y)
    for (int x = 6; x < 14; ++x) {
      const int k = x - 5;  // samples into the hole
      EXPECT_EQ(image.colour.at(x, y), k <= 3 ? stripe(11 - x) : stripe(5)) << x << ", " << y;
      EXPECT_NE(image.colour.at(x, y), kForeground);
    }
}

TEST(HoleFill, CoveredPixelsAndTheHoleMaskStayAsTheyWere) {
  const WarpedImage before = disocclusion(32, 0, 10, 18);
  for (const HoleFill rule : kAllRules) {
    WarpedImage after = before;
    fill_holes_from_background(after, rule);
    EXPECT_EQ(after.holes, before.holes);
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 32; ++x) {
        if (before.holes.at(x, y)) continue;
        EXPECT_FLOAT_EQ(after.delta.at(x, y), before.delta.at(x, y));
        for (int c = 0; c < 3; ++c) EXPECT_EQ(after.colour.at(x, y, c), before.colour.at(x, y, c));
      }
    // Filling again replaces the fill: the fill reads covered pixels only.
    WarpedImage twice = after;
    fill_holes_from_background(twice, rule);
    EXPECT_EQ(twice.colour, after.colour);
  }
}

}  // namespace
}  // namespace stereocast
