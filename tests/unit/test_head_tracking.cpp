// The whole receiver geometry on a synthetic scene: default placement, tracked eyes, warp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "stereocast/display.h"
#include "stereocast/synth.h"
#include "stereocast/warp.h"

namespace stereocast {
namespace {

constexpr int kWidth = 480, kHeight = 360;

struct Receiver {
  synth::Rig rig;
  Reference reference;
  Display display;
  Placement placement;

  View eye_in_scene(const Vec3& eye) const {
    return placement.view_to_scene(display.eye_view(eye).value());
  }
};

// A screen with view 0's field of view (W/D = Nx/f), in a y-up tracker frame, viewer at +z.
Receiver make_receiver() {
  const synth::Scene scene = synth::make_scene("boxes").value();
  synth::Rig rig = synth::default_rig(scene, kWidth, kHeight);
  synth::Rendering r = synth::render(scene, rig.left);
  Screen screen;
  screen.right = {1, 0, 0};
  screen.down = {0, -1, 0};
  screen.width_m = 0.6;
  screen.height_m = 0.45;
  screen.width_px = kWidth;
  screen.height_px = kHeight;
  const double pixel = screen.width_m / kWidth;
  screen.origin = Vec3{-pixel * (kWidth - 1) / 2, pixel * (kHeight - 1) / 2, 0};
  Viewer viewer;
  viewer.nominal_distance_m = 0.6;
  Display display = Display::create(screen, viewer).value();
  Placement placement = default_placement(display, rig.left, r.delta).value();
  Reference reference =
      Reference::create(rig.left, std::move(r.colour), std::move(r.delta)).value();
  return {rig, std::move(reference), std::move(display), placement};
}

TEST(HeadTracking, TheNominalEyeSeesViewZero) {
  const Receiver rx = make_receiver();
  const WarpedImage out = warp(rx.reference, rx.eye_in_scene(rx.display.nominal_eye()));
  long differ = 0;
  int worst = 0;
  for (std::size_t i = 0; i < out.colour.size(); ++i) {
    const int d = std::abs(int(out.colour.data()[i]) - int(rx.reference.colour().data()[i]));
    differ += d != 0;
    worst = std::max(worst, d);
  }
  EXPECT_EQ(out.hole_fraction(), 0.0);
  EXPECT_LE(worst, 1);  // only rounding: the warp is the identity up to floating point
  EXPECT_LT(double(differ), 1e-3 * double(out.colour.size()));
}

// Screen pixel (u, v) at which the reference sample (x, y) appears to an eye at `eye`.
std::pair<double, double> on_screen(const Receiver& rx, const Vec3& eye, int x, int y) {
  const WarpPlan plan = WarpPlan::create(rx.reference.view(), rx.eye_in_scene(eye));
  const Vec3 xh = plan.warp(x, y, rx.reference.delta().at(x, y));
  return {xh.x / xh.z, xh.y / xh.z};
}

TEST(HeadTracking, SidewaysHeadMotionMovesPointsByTheirDistanceFromTheScreen) {
  const Receiver rx = make_receiver();
  const double D = rx.display.viewer().nominal_distance_m;
  const double pixel_m = rx.display.screen().width_m / kWidth;
  const Vec3 nominal = rx.display.nominal_eye();
  const View& view0 = rx.reference.view();
  int on_plane = 0, behind = 0, in_front = 0;
  for (const double head_shift : {0.04, -0.1}) {
    const Vec3 moved = nominal + rx.display.screen().right * head_shift;
    for (int y = 5; y < kHeight; y += 17) {
      for (int x = 3; x < kWidth; x += 13) {
        const double delta = rx.reference.delta().at(x, y);
        // The sample's signed distance behind the screen, in metres.
        const double depth_m =
            rx.placement.scale * dot(view0.ray(x, y), view0.optical_axis()) / delta;
        const double z = depth_m - D;
        const auto [u0, v0] = on_screen(rx, nominal, x, y);
        const auto [u1, v1] = on_screen(rx, moved, x, y);
        const double expected_px = head_shift * z / (D + z) / pixel_m;
        EXPECT_NEAR(u1 - u0, expected_px, 1e-6 * (1 + std::abs(expected_px))) << x << "," << y;
        EXPECT_NEAR(v1 - v0, 0.0, 1e-6);
        if (std::abs(z) < 1e-3) {
          ++on_plane;
          EXPECT_LT(std::abs(u1 - u0), 0.1) << "stays put";
        } else if (z > 0.01) {
          ++behind;
          EXPECT_GT((u1 - u0) * head_shift, 0) << "moves with the head";
        } else if (z < -0.01) {
          ++in_front;
          EXPECT_LT((u1 - u0) * head_shift, 0) << "moves against the head";
        }
      }
    }
  }
  // The median depth is on the screen: the scene has content on, behind and in front of it.
  EXPECT_GT(behind, 50);
  EXPECT_GT(in_front, 50);
  EXPECT_GT(on_plane + behind + in_front, 800);
}

TEST(HeadTracking, TheDefaultRigIsHyperStereoOnTheDisplay) {
  const Receiver rx = make_receiver();
  const double baseline_m = rx.placement.scale * norm(rx.rig.right.C() - rx.rig.left.C());
  EXPECT_GT(baseline_m, rx.display.viewer().ipd_m);
  EXPECT_LT(baseline_m, 4 * rx.display.viewer().ipd_m);
}

TEST(HeadTracking, AnEyeBehindTheScreenIsAnError) {
  const Receiver rx = make_receiver();
  const Vec3 behind = rx.display.centre() + rx.display.normal() * 0.1;
  const Result<View> v = rx.display.eye_view(behind);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.status().code(), ErrorCode::kEyeBehindScreen);
}

TEST(HeadTracking, AnAbsurdlyFarEyeIsRefusedAsSuchNotAsBehindTheScreen) {
  const Display display = centred_display(0.531, 0.299, 1920, 1080, 0.6).value();
  for (const Vec3& eye :
       {Vec3{0, 0, 1e300}, Vec3{0, 0, -1e300}, Vec3{1e300, 0, 0.6}, Vec3{0, -2e6, 0.6}}) {
    const Status status = display.eye_view(eye).status();
    EXPECT_EQ(status.code(), ErrorCode::kInvalidArgument) << status.to_string();
    EXPECT_NE(status.message().find("not a plausible position"), std::string::npos)
        << status.message();
    EXPECT_EQ(status.message().find("behind"), std::string::npos) << status.message();
  }
  // Far, but a place an eye can be: the geometry decides.
  EXPECT_TRUE(display.eye_view({0, 0, 1e5}).ok());
  EXPECT_EQ(display.eye_view({0, 0, -1e5}).status().code(), ErrorCode::kEyeBehindScreen);
}

}  // namespace
}  // namespace stereocast
