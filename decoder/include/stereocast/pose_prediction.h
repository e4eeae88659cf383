// Latency compensation (McMillan & Bishop §3: tracker latency plus render time make the scene
// "swim"): the head pose predicted forward to the moment its frame is displayed.
#pragma once

#include <span>

#include "stereocast/head_track.h"

namespace stereocast {

enum class PoseModel {
  kHold,              // the latest sample, as if there were no latency
  kConstantVelocity,  // the latest sample moved on at the head's recent linear and angular velocity
};

struct PosePrediction {
  PoseModel model = PoseModel::kConstantVelocity;
  // The velocity is measured between the latest sample and the newest one at least this old
  // (seconds): a longer window averages tracker noise, a shorter one follows turns sooner.
  // 0: the two latest samples.
  double velocity_window_s = 0.025;
};

// The pose at `time` (seconds, on the samples' clock; normally the latest sample's time
// plus the latency to display) from `history`, whose times increase. The rotation moves
// along the geodesic of the measured angular velocity, so the result is a rotation and the
// eyes stay IPD apart. An empty history gives the identity pose; one sample, or a window
// with no older sample, is held.
Pose predict_pose(std::span<const TrackSample> history, double time,
                  const PosePrediction& prediction = {});

}  // namespace stereocast
