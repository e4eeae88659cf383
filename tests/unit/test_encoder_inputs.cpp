// Given δ, depth and disparity maps become δ for the view's canonical P.
#include <gtest/gtest.h>

#include <cmath>

#include "stereocast/encoder.h"

namespace stereocast {
namespace {

TEST(EncoderInputs, MiddleburyStyleDisparityReadsWithScaleAndUnknown) {
  const RigCamera camera = default_left_camera(450, 375);
  Plane<float> raw(450, 375, 1, 0.0f);
  raw.at(10, 20) = 200.0f;  // 50 px
  const DeltaMap delta = delta_from_disparity_map(camera.view, raw, 1.0, 4.0, 0.0f).value();
  EXPECT_NEAR(delta.at(10, 20), 50.0 / 450.0, 1e-7);  // δ = D / (f·b)
  EXPECT_TRUE(std::isnan(delta.at(0, 0)));
  EXPECT_EQ(
      delta_from_disparity_map(camera.view, Plane<float>(10, 10), 1.0, 4.0, 0.0f).status().code(),
      ErrorCode::kSizeMismatch);
  EXPECT_EQ(delta_from_disparity_map(camera.view, raw, 0.0, 4.0, 0.0f).status().code(),
            ErrorCode::kInvalidArgument);
}

TEST(EncoderInputs, DepthIsOneOverZForTheCanonicalCamera) {
  const RigCamera camera = default_left_camera(64, 48);
  Plane<float> depth(64, 48, 1, 4.0f);
  depth.at(3, 3) = 0.0f;
  depth.at(4, 3) = NAN;
  const DeltaMap delta = delta_from_depth_map(camera.view, depth).value();
  EXPECT_NEAR(delta.at(0, 0), 0.25, 1e-7);
  EXPECT_NEAR(delta.at(63, 47), 0.25, 1e-7);
  EXPECT_TRUE(std::isnan(delta.at(3, 3)));
  EXPECT_TRUE(std::isnan(delta.at(4, 3)));
}

TEST(EncoderInputs, DefaultCamerasFormAUnitBaselinePair) {
  const RigCamera left = default_left_camera(640, 480), right = default_right_camera(640, 480);
  EXPECT_EQ(left.name, "left");
  EXPECT_EQ(right.name, "right");
  EXPECT_EQ(right.view.C(), (Vec3{1, 0, 0}));
  EXPECT_NEAR(norm(left.view.U()), 1.0 / 640, 1e-15);
  // Pixel (cx, cy) looks along the optical axis.
  const Vec3 d = left.view.ray(319.5, 239.5);
  EXPECT_NEAR(d.x, 0, 1e-12);
  EXPECT_NEAR(d.y, 0, 1e-12);
}

}  // namespace
}  // namespace stereocast
