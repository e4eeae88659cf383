#include "stereocast/placement.h"

#include <cassert>
#include <cmath>
#include <utility>

namespace stereocast {

Result<Placement> Placement::create(double scale, const Mat3& R, const Vec3& t) {
  if (!std::isfinite(scale) || !(scale > 0))
    return Status(ErrorCode::kInvalidArgument,
                  "placement scale must be positive and finite, got " + std::to_string(scale));
  if (!R.is_finite() || !is_finite(t))
    return Status(ErrorCode::kInvalidArgument, "placement contains NaN or infinity");
  if (max_abs_difference(R.transposed() * R, Mat3::identity()) > 1e-6 || R.determinant() < 0)
    return Status(ErrorCode::kInvalidArgument,
                  "placement rotation is not a rotation matrix (RᵀR != I or det < 0)");
  return Placement{scale, R, t};
}

View Placement::view_to_scene(const View& tracker_view) const {
  Result<View> scene_view =
      View::from_p(to_scene(tracker_view.C()), R.transposed() * tracker_view.P() * (1 / scale),
                   tracker_view.width(), tracker_view.height());
  assert(scene_view.ok() && "a Placement is a similarity: finite, scale > 0, R a rotation");
  return std::move(scene_view).value();
}

}  // namespace stereocast
