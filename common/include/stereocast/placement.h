// Where a scene stands in front of a display: a similarity transform from scene units (the
// reference cameras' arbitrary scale) to the tracker frame (metres).
#pragma once

#include "stereocast/camera.h"
#include "stereocast/geometry.h"
#include "stereocast/status.h"

namespace stereocast {

// X_tracker = scale · R · X_scene + t, with scale > 0 and R a rotation.
struct Placement {
  double scale = 1;
  Mat3 R = Mat3::identity();
  Vec3 t;

  // Checks what a placement read from input must satisfy: finite, scale > 0, R a rotation
  // (RᵀR = I to 1e-6, det R = +1). kInvalidArgument otherwise, naming what is wrong.
  static Result<Placement> create(double scale, const Mat3& R, const Vec3& t);

  Vec3 to_tracker(const Vec3& X_scene) const { return scale * (R * X_scene) + t; }
  Vec3 to_scene(const Vec3& X_tracker) const { return (R.transposed() * (X_tracker - t)) / scale; }
  // A tracker-frame view expressed in scene units: C_s = to_scene(C), P_s = Rᵀ·P / s.
  // Requires a valid placement (as create() checks); asserted.
  View view_to_scene(const View& tracker_view) const;
};

}  // namespace stereocast
