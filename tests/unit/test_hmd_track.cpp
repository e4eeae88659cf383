// Head-mounted-display tracks (spec/track.md, "HMD tracks"): parsing, and the eye views.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "stereocast/display.h"
#include "stereocast/hmd_track.h"

namespace stereocast {
namespace {

// Two times, both eyes 64 mm apart, looking along −z; OpenXR-like asymmetric fields.
constexpr const char* kTrack =
    "# t, eye, px, py, pz, qx, qy, qz, qw, angle_left, angle_right, angle_up, angle_down\n"
    "t,eye,px,py,pz,qx,qy,qz,qw,angle_left,angle_right,angle_up,angle_down\n"
    "0.0, left, -0.032, 1.6, 0.5, 0, 0, 0, 1, -0.9, 0.7, 0.8, -0.85\n"
    "0.0, right, 0.032, 1.6, 0.5, 0, 0, 0, 1, -0.7, 0.9, 0.8, -0.85\n"
    "0.011 right 0.033 1.6 0.5 0 0.7071067811865476 0 0.7071067811865476 -0.7 0.9 0.8 -0.85\n"
    "0.011 left -0.031 1.6 0.5 0 0.7071067811865476 0 0.7071067811865476 -0.9 0.7 0.8 -0.85\n";

Status parse_error(const std::string& text) { return parse_hmd_track(text, "hmd.csv").status(); }

void expect_error(const std::string& text, const std::string& fragment) {
  const Status s = parse_error(text);
  EXPECT_EQ(s.code(), ErrorCode::kParseError) << text;
  EXPECT_NE(s.message().find(fragment), std::string::npos) << s.message();
}

TEST(HmdTrack, ParsesEyesInEitherOrder) {
  EXPECT_TRUE(is_hmd_track(kTrack));
  const HmdTrack track = parse_hmd_track(kTrack, "hmd.csv").value();
  ASSERT_EQ(track.samples.size(), 2u);
  const HmdSample& s0 = track.samples[0];
  EXPECT_EQ(s0.t, 0.0);
  EXPECT_EQ(s0.left.position, (Vec3{-0.032, 1.6, 0.5}));
  EXPECT_EQ(s0.right.position, (Vec3{0.032, 1.6, 0.5}));
  EXPECT_EQ(s0.left.fov.angle_left, -0.9);
  EXPECT_EQ(s0.left.fov.angle_down, -0.85);
  // x, y, z, w = (0, sin 45°, 0, cos 45°): a quarter turn about +y, so the eye's −z (its
  // view direction) becomes the tracker's −x.
  const HmdSample& s1 = track.samples[1];
  EXPECT_EQ(s1.t, 0.011);
  EXPECT_EQ(s1.left.position, (Vec3{-0.031, 1.6, 0.5}));
  const Vec3 forward = s1.left.orientation * Vec3{0, 0, -1};
  EXPECT_NEAR(forward.x, -1, 1e-12);
  EXPECT_NEAR(forward.z, 0, 1e-12);
}

TEST(HmdTrack, RecognisedOnlyByItsEyeColumn) {
  EXPECT_FALSE(is_hmd_track("0 0 0 0.6 1 0 0 0\n"));
  EXPECT_FALSE(is_hmd_track("X,Y,Z,Yaw,Pitch,Roll\n0,0,0,0,0,0\n"));
  EXPECT_FALSE(is_hmd_track(""));
  EXPECT_TRUE(is_hmd_track("\n# comment\n1 right 0 0 0 0 0 0 1 -1 1 1 -1\n"));
}

TEST(HmdTrack, MalformedLinesAreNamed) {
  const std::string eye = ", 0, 0, 0.5, 0, 0, 0, 1, -0.8, 0.8, 0.8, -0.8\n";
  const std::string pair = "0, left" + eye + "0, right" + eye;
  EXPECT_TRUE(parse_hmd_track(pair, "hmd.csv").ok());
  expect_error("0, left, 0, 0, 0.5, 0, 0, 0, 1, -0.8, 0.8, 0.8\n",
               "hmd.csv:1: expected 13 columns");
  expect_error("0, centre" + eye, "column 2 (eye) is 'centre': expected left or right");
  expect_error("0, left, 0, 0, nan, 0, 0, 0, 1, -0.8, 0.8, 0.8, -0.8\n", "column 5 (pz) is 'nan'");
  expect_error("0, left, 0, 0, 0.5, 0, 0, 0, 1, -0.8, 0.8, 0.8, down\n", "column 13 (angle_down)");
  expect_error("0, left, 0, 0, 0.5, 0, 0, 0, 0, -0.8, 0.8, 0.8, -0.8\n", "hmd.csv:1:");
  expect_error("0, left, 0, 0, 0.5, 0, 0, 0, 1, -1.6, 0.8, 0.8, -0.8\n", "angle_left is");
  expect_error("0, left, 0, 0, 0.5, 0, 0, 0, 1, 0.8, -0.8, 0.8, -0.8\n",
               "angle_left (0.800000) must be less than angle_right");
  expect_error("0, left, 0, 0, 0.5, 0, 0, 0, 1, -0.8, 0.8, -0.8, 0.8\n",
               "angle_down (0.800000) must be less than angle_up");
  expect_error("0, left, 0, 0, 2e6, 0, 0, 0, 1, -0.8, 0.8, 0.8, -0.8\n", "hmd.csv:1:");
  expect_error("", "no samples");
}

TEST(HmdTrack, EachTimeNeedsBothEyesOnce) {
  const std::string eye = ", 0, 0, 0.5, 0, 0, 0, 1, -0.8, 0.8, 0.8, -0.8\n";
  expect_error("0, left" + eye + "0.1, left" + eye + "0.1, right" + eye,
               "hmd.csv:1: t = 0.000000 s has a left eye but no right eye");
  expect_error("0, left" + eye + "0, right" + eye + "0.1, right" + eye,
               "hmd.csv:3: t = 0.100000 s has a right eye but no left eye");
  expect_error("0, left" + eye + "0, left" + eye, "hmd.csv:2: a second left eye for t = 0");
  expect_error("0.2, left" + eye + "0.2, right" + eye + "0.1, left" + eye + "0.1, right" + eye,
               "hmd.csv:3: time goes backwards");
}

TEST(HmdTrack, EyeViewSpansTheFieldOfView) {
  HmdEye eye{{0.1, 1.5, 0.4}, Mat3::identity(), {-0.9, 0.7, 0.8, -0.6}};
  const View v = hmd_eye_view(eye, 200, 100).value();
  EXPECT_EQ(v.C(), eye.position);
  EXPECT_EQ(v.width(), 200);
  // The image's edges (pixel centre ± ½) lie at the field's angles; the eye looks along −z.
  const Vec3 top_left = v.ray(-0.5, -0.5), bottom_right = v.ray(199.5, 99.5);
  EXPECT_NEAR(top_left.x / -top_left.z, std::tan(-0.9), 1e-12);
  EXPECT_NEAR(top_left.y / -top_left.z, std::tan(0.8), 1e-12);
  EXPECT_NEAR(bottom_right.x / -bottom_right.z, std::tan(0.7), 1e-12);
  EXPECT_NEAR(bottom_right.y / -bottom_right.z, std::tan(-0.6), 1e-12);
  EXPECT_NEAR(v.optical_axis().z, -1, 1e-12);
  EXPECT_FALSE(hmd_eye_view({{0, 0, 0}, Mat3::identity(), {0.5, 0.4, 0.8, -0.6}}, 10, 10).ok());
}

// An HMD eye whose field is the screen's frustum from that eye sees what the display's
// off-axis projection of the same eye sees: the same rays, P equal up to scale.
TEST(HmdTrack, EyeViewOfTheScreenFrustumIsTheDisplaysView) {
  const Display display = centred_display(0.5, 0.3, 100, 60, 0.6).value();
  const Vec3 e{0.04, -0.02, 0.55};
  const double l = std::atan((-0.25 - e.x) / e.z), r = std::atan((0.25 - e.x) / e.z);
  const double u = std::atan((0.15 - e.y) / e.z), d = std::atan((-0.15 - e.y) / e.z);
  const View hmd = hmd_eye_view({e, Mat3::identity(), {l, r, u, d}}, 100, 60).value();
  const View screen = display.eye_view(e).value();
  const double scale = screen.O().z / hmd.O().z;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(hmd.P()(k, c) * scale, screen.P()(k, c), 1e-12);
}

}  // namespace
}  // namespace stereocast
