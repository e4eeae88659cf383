#include "stereocast/geometry.h"

#include <algorithm>

namespace stereocast {

bool Mat3::is_finite() const {
  for (const auto& r : m)
    for (double v : r)
      if (!std::isfinite(v)) return false;
  return true;
}

std::optional<Mat3> inverse(const Mat3& a) {
  if (!a.is_finite()) return std::nullopt;
  const Vec3 c0 = a.col(0), c1 = a.col(1), c2 = a.col(2);
  const double det = dot(c0, cross(c1, c2));
  const double scale = norm(c0) * norm(c1) * norm(c2);
  if (!(scale > 0) || !(std::abs(det) > 1e-12 * scale)) return std::nullopt;
  // The rows of the inverse are the cross products of the columns, divided by det.
  const double inv_det = 1.0 / det;
  return Mat3::from_rows(cross(c1, c2) * inv_det, cross(c2, c0) * inv_det, cross(c0, c1) * inv_det);
}

double max_abs_difference(const Mat3& a, const Mat3& b) {
  double d = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a(r, c) - b(r, c)));
  return d;
}

}  // namespace stereocast
