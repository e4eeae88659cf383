// The head-tracked display: screen and eye views, tracker poses, eyes, and the default
// placement of the scene in front of the screen (spec/conventions.md, "The head-tracked display").
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include "stereocast/display.h"

namespace stereocast {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void expect_near(const Vec3& actual, const Vec3& expected, double tolerance) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

// Rodrigues' formula: the rotation by `angle` about the unit `axis`, written independently
// of the quaternion code it checks.
Mat3 axis_angle_rotation(const Vec3& axis, double angle) {
  const Mat3 K = Mat3::from_rows({0, -axis.z, axis.y}, {axis.z, 0, -axis.x}, {-axis.y, axis.x, 0});
  const Mat3 K2 = K * K;
  Mat3 R = Mat3::identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      R(r, c) += std::sin(angle) * K(r, c) + (1 - std::cos(angle)) * K2(r, c);
  return R;
}

std::array<double, 16> as_matrix(const Mat3& R, const Vec3& p) {
  return {R(0, 0), R(0, 1), R(0, 2), p.x, R(1, 0), R(1, 1), R(1, 2), p.y,
          R(2, 0), R(2, 1), R(2, 2), p.z, 0,       0,       0,       1};
}

// A screen given by its centre point rather than by the centre of its pixel (0,0).
Screen screen_centred_at(const Vec3& centre, const Vec3& right, const Vec3& down, double width_m,
                         double height_m, int width_px, int height_px) {
  Screen screen;
  screen.origin = centre - ((width_px - 1) / 2.0) * (width_m / width_px) * right -
                  ((height_px - 1) / 2.0) * (height_m / height_px) * down;
  screen.right = right;
  screen.down = down;
  screen.width_m = width_m;
  screen.height_m = height_m;
  screen.width_px = width_px;
  screen.height_px = height_px;
  return screen;
}

Display make_display(const Screen& screen, const Viewer& viewer = {}) {
  Result<Display> display = Display::create(screen, viewer);
  EXPECT_TRUE(display.ok()) << display.status().to_string();
  return std::move(display).value();
}

// ---------------------------------------------------------------------------------------
// Display::create, centre, nominal eye

TEST(DisplayCreate, AcceptsTheDefaultsAndAxesWithinTolerance) {
  EXPECT_TRUE(Display::create(Screen{}, Viewer{}).ok());
  Screen nearly_unit;
  nearly_unit.right = {1 + 5e-7, 0, 0};
  nearly_unit.down = {4e-7, 1, 0};
  EXPECT_TRUE(Display::create(nearly_unit, Viewer{}).ok());
}

TEST(DisplayCreate, RejectsEachInvalidParameterByName) {
  struct Breakage {
    const char* named_in_message;
    std::function<void(Screen&, Viewer&)> apply;
  };
  const std::vector<Breakage> breakages = {
      {"origin", [](Screen& s, Viewer&) { s.origin.y = kNaN; }},
      {"right axis", [](Screen& s, Viewer&) { s.right.x = 2; }},
      {"right axis", [](Screen& s, Viewer&) { s.right.x = kInf; }},
      {"down axis", [](Screen& s, Viewer&) { s.down.y = 1.001; }},
      // Unit, but 0.1 away from orthogonal.
      {"orthogonal", [](Screen& s, Viewer&) { s.right.x = std::sqrt(0.99), s.right.y = 0.1; }},
      {"width_m", [](Screen& s, Viewer&) { s.width_m = 0; }},
      {"height_m", [](Screen& s, Viewer&) { s.height_m = -0.3; }},
      {"height_m", [](Screen& s, Viewer&) { s.height_m = kNaN; }},
      {"resolution", [](Screen& s, Viewer&) { s.width_px = 0; }},
      {"-1080", [](Screen& s, Viewer&) { s.height_px = -1080; }},
      {"ipd_m", [](Screen&, Viewer& v) { v.ipd_m = 0; }},
      {"ipd_m", [](Screen&, Viewer& v) { v.ipd_m = kNaN; }},
      {"receiver_to_eyes_m", [](Screen&, Viewer& v) { v.receiver_to_eyes_m.z = kInf; }},
      {"eye_axis", [](Screen&, Viewer& v) { v.eye_axis.y = 1; }},
      {"-0.6", [](Screen&, Viewer& v) { v.nominal_distance_m = -0.6; }},
  };
  for (const Breakage& breakage : breakages) {
    Screen screen;
    Viewer viewer;
    breakage.apply(screen, viewer);
    const Result<Display> display = Display::create(screen, viewer);
    ASSERT_FALSE(display.ok()) << breakage.named_in_message;
    EXPECT_EQ(display.status().code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(display.status().message().find(breakage.named_in_message), std::string::npos)
        << display.status().message();
  }
}

TEST(DisplayCreate, CentreAndNominalEyeOfAScreenAroundTheOrigin) {
  Screen screen;  // 0.6 m x 0.34 m, 1920x1080, ĥ = x, v̂ = y: n̂ = z
  screen.origin = Vec3{-0.3, -0.17, 0} + Vec3{0.3 / 1920, 0.17 / 1080, 0};
  const Display display = make_display(screen);
  expect_near(display.normal(), {0, 0, 1}, 0);
  expect_near(display.centre(), {0, 0, 0}, 1e-15);
  expect_near(display.nominal_eye(), {0, 0, -0.6}, 1e-15);
}

// ---------------------------------------------------------------------------------------
// Display::eye_view

// A screen hung at an angle in the tracker frame, so no axis is trivially aligned.
Display tilted_display() {
  const Mat3 tilt = axis_angle_rotation(normalized(Vec3{0.3, -1, 0.2}), 0.6);
  return make_display(
      screen_centred_at({0.4, 1.1, -0.8}, tilt.col(0), tilt.col(1), 0.52, 0.3, 1280, 720));
}

TEST(DisplayEyeView, APointOnTheScreenProjectsToThePixelItLiesOn) {
  const Display display = tilted_display();
  const Screen& screen = display.screen();
  const Vec3 pixel_right = (screen.width_m / screen.width_px) * screen.right;
  const Vec3 pixel_down = (screen.height_m / screen.height_px) * screen.down;
  const Vec3 n = display.normal();
  const std::vector<Vec3> eyes = {display.nominal_eye(), display.nominal_eye() + 0.2 * screen.right,
                                  display.centre() - 0.01 * n,
                                  display.centre() - 3.0 * n - 1.5 * screen.down,
                                  screen.origin - 0.4 * n - 0.3 * screen.right};
  const std::vector<std::array<double, 2>> pixels = {
      {0, 0}, {1279, 719}, {123.25, 600.5}, {639.5, 359.5}, {-50, 2000}};
  for (const Vec3& eye : eyes) {
    const Result<View> view = display.eye_view(eye);
    ASSERT_TRUE(view.ok()) << view.status().to_string();
    EXPECT_EQ(view->width(), 1280);
    EXPECT_EQ(view->height(), 720);
    for (const auto& [x, y] : pixels) {
      const View::Projection seen = view->project(screen.origin + x * pixel_right + y * pixel_down);
      EXPECT_TRUE(seen.in_front);
      EXPECT_NEAR(seen.x, x, 1e-9);
      EXPECT_NEAR(seen.y, y, 1e-9);
    }
  }
}

TEST(DisplayEyeView, BothEyesShareUAndVOnlyOFollowsTheEye) {
  const Display display = tilted_display();
  const Vec3 left = display.nominal_eye() - 0.03 * display.screen().right;
  const Vec3 right = display.nominal_eye() + 0.03 * display.screen().right;
  const Result<View> left_view = display.eye_view(left);
  const Result<View> right_view = display.eye_view(right);
  ASSERT_TRUE(left_view.ok() && right_view.ok());
  EXPECT_EQ(left_view->U(), right_view->U());
  EXPECT_EQ(left_view->V(), right_view->V());
  expect_near(left_view->U(), (0.52 / 1280) * display.screen().right, 1e-17);
  expect_near(left_view->O(), display.screen().origin - left, 1e-15);
  expect_near(right_view->O(), display.screen().origin - right, 1e-15);
  EXPECT_EQ(left_view->C(), left);
}

TEST(DisplayEyeView, AnEyeOnOrBehindTheScreenPlaneIsAnError) {
  const Display display = tilted_display();
  const Vec3 n = display.normal();
  for (const Vec3& eye : {display.screen().origin, display.centre(),
                          display.centre() + 1e-3 * n + 0.2 * display.screen().down,
                          display.nominal_eye() + 5.0 * n}) {
    const Result<View> view = display.eye_view(eye);
    ASSERT_FALSE(view.ok());
    EXPECT_EQ(view.status().code(), ErrorCode::kEyeBehindScreen);
    EXPECT_NE(view.status().message().find("behind the screen"), std::string::npos);
  }
}

TEST(DisplayEyeView, ANonFiniteEyeIsAnError) {
  const Display display = tilted_display();
  for (const Vec3& eye : {Vec3{kNaN, 0, 0}, Vec3{0, kInf, 0}, Vec3{0, 0, -kInf}}) {
    const Result<View> view = display.eye_view(eye);
    ASSERT_FALSE(view.ok());
    EXPECT_EQ(view.status().code(), ErrorCode::kInvalidArgument);
  }
}

// ---------------------------------------------------------------------------------------
// Tracker poses and eyes

TEST(PoseFromMatrix, ARotationAndTranslationRoundTrip) {
  const Mat3 R = axis_angle_rotation(normalized(Vec3{1, 2, 3}), 0.7);
  const Vec3 p{0.1, -0.2, 1.5};
  const Result<Pose> pose = pose_from_matrix(as_matrix(R, p));
  ASSERT_TRUE(pose.ok()) << pose.status().to_string();
  EXPECT_LE(max_abs_difference(pose->R, R), 1e-15);
  EXPECT_EQ(pose->p, p);
}

TEST(PoseFromMatrix, NonFiniteEntriesAreErrors) {
  const std::array<double, 16> identity = as_matrix(Mat3::identity(), {1, 2, 3});
  for (std::size_t i = 0; i < identity.size(); ++i) {
    for (const double bad : {kNaN, kInf}) {
      std::array<double, 16> matrix = identity;
      matrix[i] = bad;
      const Result<Pose> pose = pose_from_matrix(matrix);
      ASSERT_FALSE(pose.ok()) << "entry " << i;
      EXPECT_EQ(pose.status().code(), ErrorCode::kInvalidArgument);
    }
  }
}

TEST(PoseFromMatrix, AMatrixThatIsNotARotationIsAnError) {
  const Mat3 scaled = Mat3::identity() * 2.0;
  const Mat3 sheared = Mat3::from_rows({1, 0.1, 0}, {0, 1, 0}, {0, 0, 1});
  const Mat3 reflection = Mat3::from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, -1});
  const Mat3 off_by_a_millimetre_per_metre = Mat3::from_rows({1.001, 0, 0}, {0, 1, 0}, {0, 0, 1});
  for (const Mat3& R : {scaled, sheared, reflection, off_by_a_millimetre_per_metre}) {
    const Result<Pose> pose = pose_from_matrix(as_matrix(R, {0, 0, 0}));
    ASSERT_FALSE(pose.ok());
    EXPECT_EQ(pose.status().code(), ErrorCode::kInvalidArgument);
  }
}

TEST(PoseFromMatrix, ALastRowOtherThanZeroZeroZeroOneIsAnError) {
  for (const std::array<double, 4> last_row :
       {std::array<double, 4>{0, 0, 0, 2}, {0, 0.1, 0, 1}, {0, 0, 0, 0}, {1, 0, 0, 1}}) {
    std::array<double, 16> matrix = as_matrix(Mat3::identity(), {0, 0, 0});
    for (std::size_t c = 0; c < 4; ++c) matrix[12 + c] = last_row[c];
    const Result<Pose> pose = pose_from_matrix(matrix);
    ASSERT_FALSE(pose.ok());
    EXPECT_EQ(pose.status().code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(pose.status().message().find("last row"), std::string::npos);
  }
}

TEST(PoseFromMatrix, ANoisyTrackerRotationBecomesTheNearestRotation) {
  Mat3 noisy = axis_angle_rotation(normalized(Vec3{-1, 0.5, 2}), 2.1);
  noisy(0, 1) += 4e-5;
  noisy(2, 2) -= 3e-5;
  const Result<Pose> pose = pose_from_matrix(as_matrix(noisy, {0.5, 0.5, 0.5}));
  ASSERT_TRUE(pose.ok()) << pose.status().to_string();
  EXPECT_LE(max_abs_difference(pose->R.transposed() * pose->R, Mat3::identity()), 1e-15);
  EXPECT_NEAR(pose->R.determinant(), 1, 1e-15);
  EXPECT_LE(max_abs_difference(pose->R, noisy), 1e-4);
}

TEST(PoseFromQuaternion, MatchesAKnownRotation) {
  // 90° about z: x → y, y → −x.
  const double half = std::numbers::sqrt2 / 2;
  const Result<Pose> quarter_turn = pose_from_quaternion({1, 2, 3}, half, 0, 0, half);
  ASSERT_TRUE(quarter_turn.ok());
  EXPECT_LE(max_abs_difference(quarter_turn->R, Mat3::from_rows({0, -1, 0}, {1, 0, 0}, {0, 0, 1})),
            1e-15);
  EXPECT_EQ(quarter_turn->p, (Vec3{1, 2, 3}));

  const Vec3 axis = normalized(Vec3{1, 2, 3});
  const double angle = 0.7;
  const Mat3 expected = axis_angle_rotation(axis, angle);
  const double c = std::cos(angle / 2), s = std::sin(angle / 2);
  for (const double factor : {1.0, 7.0, -1.0, 1e-200}) {
    const Result<Pose> pose = pose_from_quaternion({0, 0, 0}, factor * c, factor * s * axis.x,
                                                   factor * s * axis.y, factor * s * axis.z);
    ASSERT_TRUE(pose.ok()) << "factor " << factor;
    EXPECT_LE(max_abs_difference(pose->R, expected), 1e-15) << "factor " << factor;
  }
}

TEST(PoseFromQuaternion, ItsRotationIsAcceptedByPoseFromMatrix) {
  const Result<Pose> pose = pose_from_quaternion({0.3, 1.7, 0.2}, 0.9, -0.2, 0.3, 0.25);
  ASSERT_TRUE(pose.ok());
  const Result<Pose> again = pose_from_matrix(as_matrix(pose->R, pose->p));
  ASSERT_TRUE(again.ok()) << again.status().to_string();
  EXPECT_LE(max_abs_difference(again->R, pose->R), 1e-15);
  EXPECT_EQ(again->p, pose->p);
}

TEST(PoseFromQuaternion, ZeroOrNonFiniteInputIsAnError) {
  for (const Result<Pose>& pose :
       {pose_from_quaternion({0, 0, 0}, 0, 0, 0, 0), pose_from_quaternion({0, 0, 0}, kNaN, 0, 0, 0),
        pose_from_quaternion({0, 0, 0}, 1, 0, kInf, 0),
        pose_from_quaternion({kNaN, 0, 0}, 1, 0, 0, 0)}) {
    ASSERT_FALSE(pose.ok());
    EXPECT_EQ(pose.status().code(), ErrorCode::kInvalidArgument);
  }
}

Viewer glasses_viewer() {
  Viewer viewer;
  viewer.ipd_m = 0.063;
  viewer.receiver_to_eyes_m = {0, -0.07, 0.09};
  viewer.eye_axis = {1, 0, 0};
  return viewer;
}

TEST(EyesForPose, AnIdentityPoseOffsetsTheEyesAlongTheEyeAxis) {
  const Display display = make_display(Screen{}, glasses_viewer());
  const Vec3 p{0.2, 1.5, 0.8};
  const EyePair eyes = eyes_for_pose(display, Pose{Mat3::identity(), p});
  expect_near(eyes.left, p + Vec3{-0.0315, -0.07, 0.09}, 1e-15);
  expect_near(eyes.right, p + Vec3{0.0315, -0.07, 0.09}, 1e-15);
  EXPECT_NEAR(norm(eyes.right - eyes.left), 0.063, 1e-15);
}

TEST(EyesForPose, ARotatedPoseRotatesTheOffsetAndTheEyeAxis) {
  const Display display = make_display(Screen{}, glasses_viewer());
  // A quarter turn about y: receiver x → tracker −z, receiver z → tracker x.
  const Mat3 quarter_turn_about_y = Mat3::from_rows({0, 0, 1}, {0, 1, 0}, {-1, 0, 0});
  const Result<Pose> pose = pose_from_matrix(as_matrix(quarter_turn_about_y, {0.2, 1.5, 0.8}));
  ASSERT_TRUE(pose.ok());
  const EyePair eyes = eyes_for_pose(display, *pose);
  const Vec3 midpoint = Vec3{0.2, 1.5, 0.8} + Vec3{0.09, -0.07, 0};
  expect_near(eyes.left, midpoint + Vec3{0, 0, 0.0315}, 1e-15);
  expect_near(eyes.right, midpoint - Vec3{0, 0, 0.0315}, 1e-15);
}

TEST(EyesForPose, TheEyesAreExactlyOneIpdApartForAnyPose) {
  const Display display = make_display(Screen{}, glasses_viewer());
  for (const std::array<double, 4> q : {std::array<double, 4>{0.9, -0.2, 0.3, 0.25},
                                        {0.1, 0.7, -0.7, 0.05},
                                        {-0.5, 0.5, 0.5, -0.5}}) {
    const Result<Pose> pose = pose_from_quaternion({-0.4, 1.2, 2.0}, q[0], q[1], q[2], q[3]);
    ASSERT_TRUE(pose.ok());
    const EyePair eyes = eyes_for_pose(display, *pose);
    EXPECT_NEAR(norm(eyes.right - eyes.left), 0.063, 1e-15);
    expect_near((eyes.left + eyes.right) / 2,
                pose->p + pose->R * glasses_viewer().receiver_to_eyes_m, 1e-15);
  }
}

// ---------------------------------------------------------------------------------------
// Placement

TEST(PlacementViewToScene, ProjectsScenePointsWhereTheTrackerViewProjectsThem) {
  Placement placement;
  placement.scale = 0.25;
  placement.R = axis_angle_rotation(normalized(Vec3{2, -1, 1}), 1.1);
  placement.t = {0.3, 1.4, -0.2};
  const Result<View> tracker_view = tilted_display().eye_view(tilted_display().nominal_eye());
  ASSERT_TRUE(tracker_view.ok());
  const View scene_view = placement.view_to_scene(*tracker_view);
  expect_near(scene_view.C(), placement.to_scene(tracker_view->C()), 1e-14);
  for (const Vec3& X : {Vec3{0.5, 1.0, -1.5}, Vec3{0.1, 0.9, -2.5}, Vec3{0.7, 1.3, -1.0}}) {
    const View::Projection in_tracker = tracker_view->project(X);
    const View::Projection in_scene = scene_view.project(placement.to_scene(X));
    EXPECT_NEAR(in_scene.x, in_tracker.x, 1e-9);
    EXPECT_NEAR(in_scene.y, in_tracker.y, 1e-9);
    EXPECT_EQ(in_scene.in_front, in_tracker.in_front);
  }
}

// View 0: the 480x360 pinhole (f = 480) at the origin; δ = 1/Z. Most of the picture is a
// fronto-parallel plane at the median depth Z = 4 (δ exact in float), with a nearer strip
// (Z = 2), a further one (Z = 16), unknown rows and rows at infinity.
constexpr int kWidth = 480, kHeight = 360;
constexpr double kMedianDepth = 4;

DeltaMap stage_delta_map(const View& view0) {
  DeltaMap delta(view0.width(), view0.height());
  for (int y = 0; y < delta.height(); ++y) {
    for (int x = 0; x < delta.width(); ++x) {
      const double depth = x < 48 ? 2.0 : (x >= 432 ? 16.0 : kMedianDepth);
      float& sample = delta.at(x, y);
      if (y < 18)
        sample = kUnknownDelta;
      else if (y >= 342)
        sample = 0;  // sky
      else
        sample = static_cast<float>(delta_from_depth(view0, x, y, depth));
    }
  }
  return delta;
}

// A screen with the same field of view as view 0 (W/D = Nx/f): 0.6 m x 0.45 m, 480x360 px,
// seen from 0.6 m, hung in a tracker frame with y up and the viewer on the +z side.
class HeadTrackedDisplay : public ::testing::Test {
 protected:
  static constexpr double kDistance = 0.6, kPixelSize = 0.6 / kWidth;

  void SetUp() override {
    Viewer viewer;
    viewer.nominal_distance_m = kDistance;
    display_ = make_display(
        screen_centred_at({0, 1.2, 0}, {1, 0, 0}, {0, -1, 0}, 0.6, 0.45, kWidth, kHeight), viewer);
    Result<Placement> placement = default_placement(*display_, view0_, stage_delta_map(view0_));
    ASSERT_TRUE(placement.ok()) << placement.status().to_string();
    placement_ = *placement;
  }

  // The eye's view in scene units.
  View scene_view_of_eye(const Vec3& eye) const {
    Result<View> view = display_->eye_view(eye);
    EXPECT_TRUE(view.ok()) << view.status().to_string();
    return placement_.view_to_scene(*view);
  }

  const View view0_ = View::pinhole(kWidth, kHeight, 480, {0, 0, 0}).value();
  std::optional<Display> display_;
  Placement placement_;
};

TEST_F(HeadTrackedDisplay, TheNominalEyeIsViewZerosCentre) {
  expect_near(placement_.to_scene(display_->nominal_eye()), view0_.C(), 1e-12);
  EXPECT_NEAR(placement_.scale, kDistance / kMedianDepth, 1e-15);
}

TEST_F(HeadTrackedDisplay, ViewZerosOpticalAxisRunsAlongTheScreenNormal) {
  expect_near(placement_.R * view0_.optical_axis(), display_->normal(), 1e-15);
  expect_near(placement_.R * Vec3{1, 0, 0}, display_->screen().right, 1e-15);
  EXPECT_LE(max_abs_difference(placement_.R.transposed() * placement_.R, Mat3::identity()), 1e-15);
}

TEST_F(HeadTrackedDisplay, TheMedianDepthOnTheAxisLiesAtTheScreenCentre) {
  const Vec3 on_axis = view0_.C() + kMedianDepth * view0_.optical_axis();
  expect_near(placement_.to_tracker(on_axis), display_->centre(), 1e-12);
}

TEST_F(HeadTrackedDisplay, TheNominalEyeReproducesViewZero) {
  const View nominal = scene_view_of_eye(display_->nominal_eye());
  for (const auto& [x, y] : {std::array<double, 2>{0, 0}, {479, 359}, {100.5, 250.25}}) {
    for (const double delta : {1.0, 0.25, 0.05, 0.001}) {
      const View::Projection seen = nominal.project(view0_.point_at(x, y, delta));
      EXPECT_TRUE(seen.in_front);
      EXPECT_NEAR(seen.x, x, 1e-9);
      EXPECT_NEAR(seen.y, y, 1e-9);
    }
  }
}

TEST_F(HeadTrackedDisplay, PointsOnTheScreenPlaneStayPutAsTheHeadMoves) {
  const Vec3 nominal = display_->nominal_eye();
  for (const Vec3& eye : {nominal + Vec3{0.05, 0, 0}, nominal + Vec3{0, -0.04, -0.1},
                          nominal + Vec3{-0.2, 0.1, 0.3}}) {
    const View view = scene_view_of_eye(eye);
    for (const auto& [x, y] : {std::array<double, 2>{0, 0}, {100, 50}, {400.5, 300}}) {
      const View::Projection seen = view.project(view0_.point_at(x, y, 1 / kMedianDepth));
      EXPECT_NEAR(seen.x, x, 1e-9);
      EXPECT_NEAR(seen.y, y, 1e-9);
    }
  }
}

// A head moved sideways by Δ sees a point at signed distance z behind the screen (on the
// nominal line of sight through the centre) shifted on the screen by Δ·z/(D + z): with the
// head when z > 0, against it when z < 0, in proportion to z while z is small.
TEST_F(HeadTrackedDisplay, ParallaxFollowsTheDistanceFromTheScreen) {
  const Vec3 n = display_->normal(), right = display_->screen().right;
  const double centre_x = (kWidth - 1) / 2.0, centre_y = (kHeight - 1) / 2.0;
  for (const double head_shift : {0.05, -0.03}) {
    const View view = scene_view_of_eye(display_->nominal_eye() + head_shift * right);
    for (const double z : {-0.3, -0.1, -0.001, 0.0, 0.001, 0.1, 0.3, 1.0, 5.0}) {
      const Vec3 point = placement_.to_scene(display_->centre() + z * n);
      const View::Projection seen = view.project(point);
      const double shift_m = (seen.x - centre_x) * kPixelSize;
      EXPECT_NEAR(shift_m, head_shift * z / (kDistance + z), 1e-12) << "z = " << z;
      EXPECT_NEAR(seen.y, centre_y, 1e-9);
      if (z != 0) {
        EXPECT_EQ(shift_m > 0, (head_shift > 0) == (z > 0)) << "z = " << z;
      }
    }
  }
  // Near the screen the shift is Δ·z/D to first order.
  const View view = scene_view_of_eye(display_->nominal_eye() + 0.05 * right);
  const double shift_m =
      (view.project(placement_.to_scene(display_->centre() + 0.002 * n)).x - centre_x) * kPixelSize;
  EXPECT_NEAR(shift_m / (0.05 * 0.002 / kDistance), 1, 0.004);
}

TEST(DefaultPlacement, DoesNotDependOnTheScaleOfPOrOfTheScene) {
  const Display display = make_display(
      screen_centred_at({0, 1.2, 0}, {1, 0, 0}, {0, -1, 0}, 0.6, 0.45, kWidth, kHeight));
  const View view0 = View::pinhole(kWidth, kHeight, 480, {0, 0, 0}).value();
  const DeltaMap delta0 = stage_delta_map(view0);
  const Result<Placement> reference = default_placement(display, view0, delta0);
  ASSERT_TRUE(reference.ok());

  // (3·P, 3·δ) describes the same points.
  const View tripled = View::from_p(view0.C(), view0.P() * 3.0, kWidth, kHeight).value();
  DeltaMap tripled_delta = delta0;
  for (std::size_t i = 0; i < tripled_delta.size(); ++i) tripled_delta.data()[i] *= 3;
  const Result<Placement> same = default_placement(display, tripled, tripled_delta);
  ASSERT_TRUE(same.ok());
  EXPECT_NEAR(same->scale, reference->scale, 1e-15);
  EXPECT_LE(max_abs_difference(same->R, reference->R), 1e-15);
  expect_near(same->t, reference->t, 1e-15);

  // A scene twice as deep is placed at half the scale.
  DeltaMap halved_delta = delta0;
  for (std::size_t i = 0; i < halved_delta.size(); ++i) halved_delta.data()[i] /= 2;
  const Result<Placement> deeper = default_placement(display, view0, halved_delta);
  ASSERT_TRUE(deeper.ok());
  EXPECT_NEAR(deeper->scale, reference->scale / 2, 1e-15);
}

TEST(DefaultPlacement, PlacesARotatedViewZeroInATiltedDisplay) {
  const Display display = tilted_display();
  const Mat3 world_to_camera = axis_angle_rotation(normalized(Vec3{0.2, 1, -0.4}), 0.9);
  const Mat3 K = Mat3::from_rows({500, 0, 319.5}, {0, 500, 239.5}, {0, 0, 1});
  const View view0 = View::from_krc(K, world_to_camera, {1, -2, 3}, 640, 480).value();
  const DeltaMap delta0(640, 480, 1, 0.125f);  // everything at Z = 8
  const Result<Placement> placement = default_placement(display, view0, delta0);
  ASSERT_TRUE(placement.ok()) << placement.status().to_string();

  expect_near(placement->to_scene(display.nominal_eye()), view0.C(), 1e-12);
  expect_near(placement->R * view0.optical_axis(), display.normal(), 1e-14);
  expect_near(placement->R * normalized(view0.U()), display.screen().right, 1e-14);
  expect_near(placement->to_tracker(view0.point_at(319.5, 239.5, 0.125)), display.centre(), 1e-12);
  EXPECT_NEAR(placement->scale, display.viewer().nominal_distance_m / 8, 1e-15);
}

TEST(DefaultPlacement, CentresThePairOnTheNominalEyes) {
  const Display display = make_display(
      screen_centred_at({0, 1.2, 0}, {1, 0, 0}, {0, -1, 0}, 0.6, 0.45, kWidth, kHeight));
  const View view0 = View::pinhole(kWidth, kHeight, 480, {0, 0, 0}).value();
  const Vec3 right_centre{1, 0, 0};
  const Vec3 centres[] = {view0.C(), right_centre};
  const Result<Placement> pair = default_placement(display, view0, stage_delta_map(view0), centres);
  ASSERT_TRUE(pair.ok()) << pair.status().to_string();
  // The middle of the baseline at the nominal eye: the nominal eyes are symmetric about it.
  expect_near(pair->to_tracker((view0.C() + right_centre) * 0.5), display.nominal_eye(), 1e-12);
  const Vec3 nominal_left = display.nominal_eye() - display.screen().right * (0.5 * 0.063);
  const Vec3 nominal_right = display.nominal_eye() + display.screen().right * (0.5 * 0.063);
  EXPECT_NEAR(norm(pair->to_scene(nominal_left) - view0.C()),
              norm(pair->to_scene(nominal_right) - right_centre), 1e-12);
  // Orientation and scale are view 0's, as for a lone view.
  const Result<Placement> alone = default_placement(display, view0, stage_delta_map(view0));
  ASSERT_TRUE(alone.ok());
  EXPECT_NEAR(pair->scale, alone->scale, 1e-15);
  EXPECT_LE(max_abs_difference(pair->R, alone->R), 1e-15);
  const Vec3 not_finite[] = {view0.C(), Vec3{NAN, 0, 0}};
  EXPECT_FALSE(default_placement(display, view0, stage_delta_map(view0), not_finite).ok());
}

DeltaMap delta_map_with(int width, int height, const std::function<float(int, int)>& sample) {
  DeltaMap delta(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) delta.at(x, y) = sample(x, y);
  return delta;
}

class DefaultPlacementErrors : public ::testing::Test {
 protected:
  const Display display_ = make_display(Screen{});
  const View view0_ = View::pinhole(64, 48, 64, {0, 0, 0}).value();
};

TEST_F(DefaultPlacementErrors, AllUnknownDeltaIsAnError) {
  const Result<Placement> placement =
      default_placement(display_, view0_, DeltaMap(64, 48, 1, kUnknownDelta));
  ASSERT_FALSE(placement.ok());
  EXPECT_EQ(placement.status().code(), ErrorCode::kInvalidArgument);
}

TEST_F(DefaultPlacementErrors, MostlyInfiniteDeltaIsAnError) {
  // 40 of 64 columns at infinity, the rest at Z = 4; unknown samples do not count.
  const DeltaMap delta = delta_map_with(
      64, 48, [](int x, int y) { return y == 0 ? kUnknownDelta : (x < 40 ? 0.0f : 0.25f); });
  const Result<Placement> placement = default_placement(display_, view0_, delta);
  ASSERT_FALSE(placement.ok());
  EXPECT_EQ(placement.status().code(), ErrorCode::kInvalidArgument);
}

TEST_F(DefaultPlacementErrors, ExactlyHalfAtInfinityStillHasAFiniteMedian) {
  const DeltaMap delta = delta_map_with(64, 48, [](int x, int) { return x < 32 ? 0.0f : 0.25f; });
  const Result<Placement> placement = default_placement(display_, view0_, delta);
  ASSERT_TRUE(placement.ok()) << placement.status().to_string();
  EXPECT_NEAR(placement->scale, display_.viewer().nominal_distance_m / 4, 1e-15);
}

TEST_F(DefaultPlacementErrors, ASizeMismatchIsAnError) {
  const Result<Placement> placement =
      default_placement(display_, view0_, DeltaMap(48, 64, 1, 0.25f));
  ASSERT_FALSE(placement.ok());
  EXPECT_EQ(placement.status().code(), ErrorCode::kSizeMismatch);
  EXPECT_NE(placement.status().message().find("48x64"), std::string::npos);
}

}  // namespace
}  // namespace stereocast
