#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stereocast/camera.h"

namespace stereocast {
namespace {

Mat3 rotation_about(const Vec3& axis, double angle) {
  const Vec3 a = normalized(axis);
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  return Mat3::from_rows({t * a.x * a.x + c, t * a.x * a.y - s * a.z, t * a.x * a.z + s * a.y},
                         {t * a.x * a.y + s * a.z, t * a.y * a.y + c, t * a.y * a.z - s * a.x},
                         {t * a.x * a.z - s * a.y, t * a.y * a.z + s * a.x, t * a.z * a.z + c});
}

TEST(Camera, PinholeHasTheCanonicalP) {
  const View v = View::pinhole(640, 480, 500, {1, 2, 3}).value();
  // U = (1,0,0)/f, V = (0,1,0)/f, O = (−cx, −cy, f)/f with cx = 319.5, cy = 239.5.
  EXPECT_DOUBLE_EQ(v.U().x, 1.0 / 500);
  EXPECT_DOUBLE_EQ(v.V().y, 1.0 / 500);
  EXPECT_DOUBLE_EQ(v.O().x, -319.5 / 500);
  EXPECT_DOUBLE_EQ(v.O().y, -239.5 / 500);
  EXPECT_DOUBLE_EQ(v.O().z, 1.0);
  EXPECT_EQ(v.optical_axis(), (Vec3{0, 0, 1}));
}

TEST(Camera, KrcIsExactlyRtransposeKinverse) {
  const Mat3 K = Mat3::from_rows({700, 0.5, 300}, {0, 690, 250}, {0, 0, 1});
  const Mat3 R = rotation_about({0.3, 1, 0.2}, 0.4);
  const View v = View::from_krc(K, R, {0, 0, 0}, 600, 500).value();
  const Mat3 expected = R.transposed() * inverse(K).value();
  EXPECT_LT(max_abs_difference(v.P(), expected), 1e-15);
  EXPECT_LT(max_abs_difference(v.P() * v.P_inverse(), Mat3::identity()), 1e-12);
}

TEST(Camera, DeltaIsInverseDepthForKrcCamerasAndRoundTripsPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1, 1);
  const Mat3 K = Mat3::from_rows({800, 0, 320}, {0, 780, 240}, {0, 0, 1});
  const Mat3 R = rotation_about({uni(rng), uni(rng), uni(rng)}, 0.7);
  const View v = View::from_krc(K, R, {0.5, -1, 2}, 640, 480).value();
  for (int i = 0; i < 100; ++i) {
    const double x = 320 + 300 * uni(rng), y = 240 + 200 * uni(rng), Z = 3 + 2 * uni(rng);
    const double delta = delta_from_depth(v, x, y, Z);
    EXPECT_NEAR(delta, 1.0 / Z, 1e-12);  // the point of P = Rᵀ·K⁻¹
    const Vec3 X = v.point_at(x, y, delta);
    EXPECT_NEAR(dot(X - v.C(), v.optical_axis()), Z, 1e-9);
    const View::Projection p = v.project(X);
    EXPECT_TRUE(p.in_front);
    EXPECT_NEAR(p.x, x, 1e-9);
    EXPECT_NEAR(p.y, y, 1e-9);
    EXPECT_NEAR(p.delta, delta, 1e-12);
    EXPECT_NEAR(delta_from_range(v, x, y, norm(X - v.C())), delta, 1e-12);
  }
}

TEST(Camera, DisparityToDeltaMatchesTheRectifiedPair) {
  // Two canonical cameras b apart along x: D = f·b/Z and δ = 1/Z = D/(f·b).
  const double f = 450, b = 0.2, Z = 4;
  const View left = View::pinhole(450, 375, f, {0, 0, 0}).value();
  const View right = View::pinhole(450, 375, f, {b, 0, 0}).value();
  const double x = 100, y = 50;
  const Vec3 X = left.point_at(x, y, 1.0 / Z);
  const double D = x - right.project(X).x;
  EXPECT_NEAR(D, f * b / Z, 1e-9);
  EXPECT_NEAR(delta_from_disparity(left, D, b), 1.0 / Z, 1e-12);
}

TEST(Camera, DeltaScalesWithP) {
  // (P, δ) and (s·P, s·δ) describe the same point.
  const View v = View::pinhole(100, 100, 80, {0, 0, 0}).value();
  const View scaled = View::from_p(v.C(), v.P() * 3.0, 100, 100).value();
  const Vec3 X = v.point_at(10, 20, 0.25);
  const Vec3 Xs = scaled.point_at(10, 20, 0.75);
  EXPECT_NEAR(norm(X - Xs), 0, 1e-12);
  EXPECT_NEAR(scaled.project(X).delta, 0.75, 1e-12);
}

TEST(Camera, RejectsSingularNonFiniteAndMirroredP) {
  const Vec3 U{1, 0, 0}, V{0, 1, 0};
  const auto singular = View::from_uvo({0, 0, 0}, U, V, U * 2.0 + V, 10, 10);
  ASSERT_FALSE(singular.ok());
  EXPECT_EQ(singular.status().code(), ErrorCode::kSingularCamera);
  EXPECT_NE(singular.status().message().find("singular"), std::string::npos);

  const auto nan = View::from_uvo({std::nan(""), 0, 0}, U, V, {0, 0, 1}, 10, 10);
  EXPECT_EQ(nan.status().code(), ErrorCode::kInvalidArgument);
  const auto mirrored = View::from_uvo({0, 0, 0}, U, V, {0, 0, -1}, 10, 10);
  EXPECT_EQ(mirrored.status().code(), ErrorCode::kInvalidArgument);
  const auto empty = View::from_uvo({0, 0, 0}, U, V, {0, 0, 1}, 0, 10);
  EXPECT_EQ(empty.status().code(), ErrorCode::kInvalidArgument);

  const Mat3 K_singular = Mat3::from_rows({0, 0, 1}, {0, 1, 1}, {0, 0, 1});
  EXPECT_EQ(View::from_krc(K_singular, Mat3::identity(), {}, 10, 10).status().code(),
            ErrorCode::kSingularCamera);
  const Mat3 not_rotation = Mat3::from_rows({1, 0.1, 0}, {0, 1, 0}, {0, 0, 1});
  const Mat3 K = Mat3::from_rows({10, 0, 5}, {0, 10, 5}, {0, 0, 1});
  EXPECT_EQ(View::from_krc(K, not_rotation, {}, 10, 10).status().code(),
            ErrorCode::kInvalidArgument);
  EXPECT_FALSE(View::pinhole(10, 10, -1, {}).ok());
}

TEST(Camera, SingularityTestDoesNotDependOnScale) {
  const Mat3 P = View::pinhole(100, 100, 80, {}).value().P();
  EXPECT_TRUE(inverse(P * 1e-9).has_value());
  EXPECT_TRUE(inverse(P * 1e9).has_value());
}

}  // namespace
}  // namespace stereocast
