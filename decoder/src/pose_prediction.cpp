#include "stereocast/pose_prediction.h"

#include <algorithm>
#include <cmath>

namespace stereocast {
namespace {

Mat3 skew(const Vec3& w) { return Mat3::from_rows({0, -w.z, w.y}, {w.z, 0, -w.x}, {-w.y, w.x, 0}); }

Mat3 add(const Mat3& a, const Mat3& b) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = a(i, j) + b(i, j);
  return r;
}

// The rotation vector (axis · angle) of R, for angles below π.
Vec3 rotation_log(const Mat3& R) {
  const Vec3 twice_sin_axis{R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1)};
  const double cos_angle = std::clamp((R(0, 0) + R(1, 1) + R(2, 2) - 1) / 2, -1.0, 1.0);
  const double angle = std::acos(cos_angle);
  const double sin_angle = std::sin(angle);
  // angle / sin(angle) → 1 as the angle → 0.
  const double scale = sin_angle > 1e-9 ? angle / sin_angle : 1.0;
  return twice_sin_axis * (0.5 * scale);
}

// Rodrigues: the rotation by |w| about w.
Mat3 rotation_exp(const Vec3& w) {
  const double angle = norm(w);
  if (angle < 1e-12) return add(Mat3::identity(), skew(w));
  const Mat3 K = skew(w / angle);
  return add(add(Mat3::identity(), K * std::sin(angle)), (K * K) * (1 - std::cos(angle)));
}

}  // namespace

Pose predict_pose(std::span<const TrackSample> history, double time,
                  const PosePrediction& prediction) {
  if (history.empty()) return {};
  const TrackSample& latest = history.back();
  if (prediction.model == PoseModel::kHold || history.size() < 2) return latest.pose;
  // The newest sample at least velocity_window_s older than the latest one.
  const TrackSample* older = nullptr;
  for (auto it = history.rbegin() + 1; it != history.rend(); ++it)
    if (latest.t - it->t >= prediction.velocity_window_s && latest.t > it->t) {
      older = &*it;
      break;
    }
  if (older == nullptr) return latest.pose;
  const double dt = latest.t - older->t, ahead = time - latest.t;
  const Vec3 velocity = (latest.pose.p - older->pose.p) / dt;
  // Angular velocity in the tracker frame: R_latest = exp(ω·dt) · R_older.
  const Vec3 angular = rotation_log(latest.pose.R * older->pose.R.transposed()) / dt;
  Pose predicted;
  predicted.p = latest.pose.p + velocity * ahead;
  predicted.R = rotation_exp(angular * ahead) * latest.pose.R;
  return predicted;
}

}  // namespace stereocast
