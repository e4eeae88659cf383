#include <gtest/gtest.h>

#include "stereocast/stereo_layout.h"

namespace stereocast {
namespace {

Image solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Image img(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      img.at(x, y, 0) = r;
      img.at(x, y, 1) = g;
      img.at(x, y, 2) = b;
    }
  return img;
}

TEST(StereoLayout, TopBottomPutsTheLeftEyeAbove) {
  const Image out =
      compose_stereo(solid(5, 3, 10, 0, 0), solid(5, 3, 20, 0, 0), StereoLayout::kTopBottom);
  EXPECT_EQ(out.width(), 5);
  EXPECT_EQ(out.height(), 6);
  EXPECT_EQ(out.at(4, 2, 0), 10);
  EXPECT_EQ(out.at(0, 3, 0), 20);
}

TEST(StereoLayout, SideBySidePutsTheLeftEyeOnTheLeftAtFullResolution) {
  const Image out =
      compose_stereo(solid(5, 3, 10, 0, 0), solid(5, 3, 20, 0, 0), StereoLayout::kSideBySide);
  EXPECT_EQ(out.width(), 10);
  EXPECT_EQ(out.height(), 3);
  EXPECT_EQ(out.at(4, 2, 0), 10);
  EXPECT_EQ(out.at(5, 0, 0), 20);
}

TEST(StereoLayout, AnaglyphSendsTheLeftEyeToRedAndTheRightToCyan) {
  const Image black = solid(2, 2, 0, 0, 0), white = solid(2, 2, 255, 255, 255);
  const Image left_only = dubois_anaglyph(white, black);
  const Image right_only = dubois_anaglyph(black, white);
  // A white left eye lights the red channel (Dubois: 0.437 + 0.449 + 0.164 > 1, clipped).
  EXPECT_EQ(left_only.at(0, 0, 0), 255);
  EXPECT_EQ(left_only.at(0, 0, 1), 0);
  EXPECT_EQ(left_only.at(0, 0, 2), 0);
  // A white right eye lights green and blue, not red.
  EXPECT_EQ(right_only.at(0, 0, 0), 0);
  EXPECT_GT(right_only.at(0, 0, 1), 240);
  EXPECT_EQ(right_only.at(0, 0, 2), 255);
  // Not a channel swap: a pure green left eye still reaches the red channel.
  const Image green_left = dubois_anaglyph(solid(2, 2, 0, 255, 0), black);
  EXPECT_GT(green_left.at(0, 0, 0), 150);
}

TEST(StereoLayout, NamesRoundTrip) {
  for (const char* name : {"separate", "top-bottom", "side-by-side", "anaglyph"})
    EXPECT_EQ(stereo_layout_name(*parse_stereo_layout(name)), name);
  EXPECT_FALSE(parse_stereo_layout("interlaced").has_value());
}

}  // namespace
}  // namespace stereocast
