// Light-field quilts (spec/quilt.md): parsing the layout, where each view's eye and tile are.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "stereocast/quilt.h"

namespace stereocast {
namespace {

TEST(Quilt, ParsesLayoutsAndRefusesBadOnes) {
  const QuiltLayout q = parse_quilt_layout("5x9", 40).value();
  EXPECT_EQ(q.columns, 5);
  EXPECT_EQ(q.rows, 9);
  EXPECT_EQ(q.views(), 45);
  EXPECT_EQ(q.view_cone_deg, 40);
  for (const char* bad : {"0x0", "0x3", "3x0", "5", "x9", "5x", "5x9x2", "-1x3", "5X9", " 5x9",
                          "5x9 ", "1e1x2", "257x1", "17x17"}) {
    const Result<QuiltLayout> r = parse_quilt_layout(bad, 40);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.status().code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find("--quilt"), std::string::npos) << r.status().message();
  }
  for (double cone : {0.0, -10.0, 120.5, 180.0, 1e9, std::nan(""), double(INFINITY)}) {
    const Result<QuiltLayout> r = parse_quilt_layout("2x2", cone);
    ASSERT_FALSE(r.ok()) << cone;
    EXPECT_NE(r.status().message().find("view cone"), std::string::npos);
  }
  EXPECT_TRUE(parse_quilt_layout("1x1", 120).ok());
  EXPECT_TRUE(parse_quilt_layout("16x16", 0.5).ok());
}

TEST(Quilt, ViewsSpanTheConeLeftToRightAboutTheNominalEye) {
  const Display display = centred_display(0.5, 0.3, 100, 60, 0.6).value();
  const QuiltLayout q = parse_quilt_layout("3x2", 30).value();
  const std::vector<Vec3> eyes = quilt_eyes(display, q);
  ASSERT_EQ(eyes.size(), 6u);
  const Vec3 nominal = display.nominal_eye();
  for (int i = 0; i < 6; ++i) {
    // θ from −15° (view 0, the cone's left edge) to +15° (view 5), the eyes on the line
    // through the nominal eye along the screen's right axis.
    const double theta = (-15 + 6.0 * i) * std::numbers::pi / 180;
    EXPECT_NEAR(eyes[i].x - nominal.x, 0.6 * std::tan(theta), 1e-12) << i;
    EXPECT_NEAR(eyes[i].y, nominal.y, 1e-12);
    EXPECT_NEAR(eyes[i].z, nominal.z, 1e-12);
    // Seen from the eye, the screen centre is at angle −θ.
    const Vec3 to_centre = display.centre() - eyes[i];
    EXPECT_NEAR(std::atan2(to_centre.x, -to_centre.z), -theta, 1e-12);
  }
  EXPECT_LT(eyes[0].x, eyes[1].x);
  // A single view is the nominal eye.
  EXPECT_EQ(quilt_eyes(display, parse_quilt_layout("1x1", 40).value())[0], nominal);
}

TEST(Quilt, TilesInLookingGlassOrder) {
  const QuiltLayout q = parse_quilt_layout("3x2", 40).value();
  // View 0 bottom-left, left to right, then upward: the last view is top-right.
  const int expected[6][2] = {{0, 10}, {4, 10}, {8, 10}, {0, 0}, {4, 0}, {8, 0}};
  for (int i = 0; i < 6; ++i) {
    const TileOrigin at = quilt_tile_origin(q, i, 4, 10);
    EXPECT_EQ(at.x, expected[i][0]) << i;
    EXPECT_EQ(at.y, expected[i][1]) << i;
  }
  Image quilt(12, 20, 3);
  for (int i = 0; i < 6; ++i) paste_tile(Image(4, 10, 3, std::uint8_t(10 + i)), q, i, quilt);
  EXPECT_EQ(quilt.at(0, 19, 0), 10);  // bottom-left
  EXPECT_EQ(quilt.at(11, 19, 2), 12);
  EXPECT_EQ(quilt.at(0, 0, 0), 13);  // top-left
  EXPECT_EQ(quilt.at(11, 0, 1), 15);
}

TEST(Quilt, SizeIsCheckedAgainstTheLimits) {
  const Display hd = centred_display(0.5, 0.3, 1920, 1080, 0.6).value();
  EXPECT_TRUE(check_quilt_size(hd, parse_quilt_layout("4x4", 40).value()).ok());
  const Status too_wide = check_quilt_size(hd, parse_quilt_layout("9x1", 40).value());
  EXPECT_EQ(too_wide.code(), ErrorCode::kLimitExceeded);
  EXPECT_NE(too_wide.message().find("17280x1080"), std::string::npos) << too_wide.message();
  // Within 16384 a side but beyond 2^26 pixels.
  EXPECT_EQ(check_quilt_size(hd, parse_quilt_layout("8x15", 40).value()).code(),
            ErrorCode::kLimitExceeded);
}

}  // namespace
}  // namespace stereocast
