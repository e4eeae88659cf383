// δ from the distance measures a user or the dense stage has: classic disparity, depth.
#include "delta_conversion.h"

#include <cmath>
#include <string>

#include "stereocast/encoder.h"

namespace stereocast {

namespace {

Status check_size(const View& view, const Plane<float>& map, const char* what) {
  if (map.width() == view.width() && map.height() == view.height()) return Status::Ok();
  return Status(ErrorCode::kSizeMismatch,
                std::string(what) + " map is " + std::to_string(map.width()) + "x" +
                    std::to_string(map.height()) + " but its view is " +
                    std::to_string(view.width()) + "x" + std::to_string(view.height()));
}

}  // namespace

Result<DeltaMap> delta_from_disparity_map(const View& view, const Plane<float>& disparity_raw,
                                          double baseline, double scale, float unknown_value) {
  STEREOCAST_RETURN_IF_ERROR(check_size(view, disparity_raw, "disparity"));
  if (!(baseline > 0) || !(scale > 0) || !std::isfinite(baseline) || !std::isfinite(scale))
    return Status(ErrorCode::kInvalidArgument, "disparity needs a positive baseline and scale");
  DeltaMap delta(view.width(), view.height(), 1, kUnknownDelta);
  const double per_pixel = norm(view.U()) / baseline;
  for (std::size_t i = 0; i < delta.size(); ++i) {
    const float raw = disparity_raw.data()[i];
    if (!std::isfinite(raw) || raw == unknown_value || raw < 0) continue;
    delta.data()[i] = static_cast<float>(raw / scale * per_pixel);
  }
  return delta;
}

Result<DeltaMap> delta_from_depth_map(const View& view, const Plane<float>& depth) {
  STEREOCAST_RETURN_IF_ERROR(check_size(view, depth, "depth"));
  DeltaMap delta(view.width(), view.height(), 1, kUnknownDelta);
  for (int y = 0; y < view.height(); ++y)
    for (int x = 0; x < view.width(); ++x) {
      const float z = depth.at(x, y);
      if (std::isfinite(z) && z > 0)
        delta.at(x, y) = static_cast<float>(delta_from_depth(view, x, y, z));
    }
  return delta;
}

namespace encoder_internal {

DeltaMap delta_from_pair_disparity(const View& view, const DisparityMap& disparity,
                                   double baseline) {
  DeltaMap delta(disparity.width(), disparity.height(), 1, kUnknownDelta);
  const double per_pixel = norm(view.U()) / baseline;
  for (std::size_t i = 0; i < delta.size(); ++i) {
    const float d = disparity.data()[i];
    if (!std::isnan(d)) delta.data()[i] = static_cast<float>(std::max(0.0f, d) * per_pixel);
  }
  return delta;
}

}  // namespace encoder_internal
}  // namespace stereocast
