// Head-pose prediction (latency compensation): exact on constant motion, and the eye-position
// error with and without prediction at 20, 40 and 60 ms on head tracks: a synthetic seated
// sway sampled at 120 Hz with tracker noise, and the sample tracks (30 Hz pose traces).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "stereocast/pose_prediction.h"

namespace stereocast {
namespace {

Mat3 rotation_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Mat3::from_rows({c, 0, s}, {0, 1, 0}, {-s, 0, c});
}
Mat3 rotation_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Mat3::from_rows({1, 0, 0}, {0, c, -s}, {0, s, c});
}

const Display& display() {
  static const Display d = Display::create(Screen{}, Viewer{}).value();
  return d;
}

double eye_error_m(const Pose& a, const Pose& b) {
  const EyePair ea = eyes_for_pose(display(), a), eb = eyes_for_pose(display(), b);
  return 0.5 * (norm(ea.left - eb.left) + norm(ea.right - eb.right));
}

TEST(PosePrediction, ConstantMotionIsPredictedExactly) {
  std::vector<TrackSample> track;
  for (int i = 0; i < 10; ++i) {
    const double t = i / 120.0;
    track.push_back({t, {rotation_y(0.5 * t), Vec3{0.1 * t, -0.02 * t, 0.6}}});
  }
  const double at = track.back().t + 0.05;
  const Pose p = predict_pose(track, at, {PoseModel::kConstantVelocity, 0});
  const Pose truth{rotation_y(0.5 * at), Vec3{0.1 * at, -0.02 * at, 0.6}};
  EXPECT_LT(eye_error_m(p, truth), 1e-9);
  EXPECT_LT(max_abs_difference(p.R, truth.R), 1e-9);
  const Pose held = predict_pose(track, at, {PoseModel::kHold, 0});
  EXPECT_EQ(held.p, track.back().pose.p);
  EXPECT_EQ(predict_pose(std::span<const TrackSample>(track.data(), 1), at).p,
            track.front().pose.p);
}

// A seated viewer swaying (about ±8 cm side to side, ±3 cm up and down, ±4 cm in depth at
// 0.3-0.7 Hz) and turning (±15° yaw, ±5° pitch): the true pose at any time.
Pose sway(double t) {
  const double two_pi = 2 * M_PI;
  const Vec3 p{0.08 * std::sin(two_pi * 0.5 * t), 0.03 * std::sin(two_pi * 0.7 * t + 1),
               0.6 + 0.04 * std::sin(two_pi * 0.3 * t + 2)};
  const Mat3 R = rotation_y(0.26 * std::sin(two_pi * 0.4 * t)) *
                 rotation_x(0.09 * std::sin(two_pi * 0.6 * t + 0.5));
  return {R, p};
}

struct ErrorRow {
  double hold_mm, predicted_mm;
};

// Mean eye error over the track at `horizon`, holding vs predicting, against `truth`.
template <typename Truth>
ErrorRow mean_errors(const std::vector<TrackSample>& track, double horizon, Truth&& truth,
                     const PosePrediction& prediction) {
  double hold = 0, predicted = 0;
  int count = 0;
  for (std::size_t i = 8; i < track.size(); ++i) {
    const double at = track[i].t + horizon;
    Pose expected;
    if (!truth(at, expected)) continue;
    const std::span<const TrackSample> seen(track.data(), i + 1);
    hold += eye_error_m(predict_pose(seen, at, {PoseModel::kHold, 0}), expected);
    predicted += eye_error_m(predict_pose(seen, at, prediction), expected);
    ++count;
  }
  return {1000 * hold / count, 1000 * predicted / count};
}

TEST(PosePrediction, SwayAt120HzWithTrackerNoise) {
  std::mt19937 rng(4);
  std::normal_distribution<double> position_noise(0, 0.0003), angle_noise(0, 0.0009);
  std::vector<TrackSample> track;
  for (int i = 0; i < 120 * 10; ++i) {
    const double t = i / 120.0;
    Pose p = sway(t);
    p.p = p.p + Vec3{position_noise(rng), position_noise(rng), position_noise(rng)};
    p.R = rotation_y(angle_noise(rng)) * rotation_x(angle_noise(rng)) * p.R;
    track.push_back({t, p});
  }
  std::printf(
      "| horizon | held (mm) | constant velocity, last two samples (mm) "
      "| constant velocity, 25 ms window (mm) |\n");
  const auto exact = [](double t, Pose& p) {
    p = sway(t);
    return true;
  };
  for (double horizon_ms : {20.0, 40.0, 60.0}) {
    const ErrorRow e = mean_errors(track, horizon_ms / 1000, exact, PosePrediction{});
    const ErrorRow raw =
        mean_errors(track, horizon_ms / 1000, exact, {PoseModel::kConstantVelocity, 0});
    std::printf("| %.0f ms | %.2f | %.2f | %.2f |\n", horizon_ms, e.hold_mm, raw.predicted_mm,
                e.predicted_mm);
    EXPECT_LT(e.predicted_mm, 0.5 * e.hold_mm) << horizon_ms << " ms";
    EXPECT_LT(e.predicted_mm, raw.predicted_mm) << "the window averages tracker noise";
  }
}

TEST(PosePrediction, SampleTracks) {
  for (const char* name : {"sway", "lean", "walk_past"}) {
    const std::string path =
        std::string(STEREOCAST_SOURCE_DIR) + "/samples/tracks/" + name + ".csv";
    TrackReadOptions options;
    options.trace_origin = display().nominal_eye();
    const HeadTrack track = read_head_track(path, options).value();
    const std::vector<TrackSample>& s = track.samples;
    // The truth between two 30 Hz samples: the eyes' poses interpolated (positions linearly,
    // the rotation held from the nearer sample: these traces turn slowly).
    const auto truth = [&](double t, Pose& p) {
      const double step = s[1].t - s[0].t;
      const std::size_t k = static_cast<std::size_t>(std::floor((t - s[0].t) / step));
      if (k + 1 >= s.size()) return false;
      const double f = (t - s[k].t) / step;
      p.p = s[k].pose.p * (1 - f) + s[k + 1].pose.p * f;
      p.R = f < 0.5 ? s[k].pose.R : s[k + 1].pose.R;
      return true;
    };
    for (double horizon_ms : {20.0, 40.0, 60.0}) {
      const ErrorRow e =
          mean_errors(s, horizon_ms / 1000, truth, {PoseModel::kConstantVelocity, 0});
      std::printf("%-10s %2.0f ms: held %.2f mm, constant velocity %.2f mm\n", name, horizon_ms,
                  e.hold_mm, e.predicted_mm);
      EXPECT_LT(e.predicted_mm, e.hold_mm) << name << ", " << horizon_ms << " ms";
    }
  }
}

}  // namespace
}  // namespace stereocast
