#include "back_projection.h"

#include <algorithm>
#include <cmath>

namespace stereocast::detail {

bool BackProjection::locate(double x, double y, double delta_prime, double& u, double& v) const {
  const Vec3 h = to_reference_.warp(x, y, delta_prime);
  if (!(h.z > 0)) return false;
  u = h.x / h.z;
  v = h.y / h.z;
  const int W = reference_->view().width(), H = reference_->view().height();
  return u > -0.5 && u < W - 0.5 && v > -0.5 && v < H - 0.5;
}

double BackProjection::parallax_rate(double x, double y, double delta_prime) const {
  // u = h.x / h.z with h = A·x̄ + δ'·e: du/dδ' = (e.x·h.z − h.x·e.z) / h.z², v alike.
  const Vec3 h = to_reference_.warp(x, y, delta_prime);
  const Vec3& e = to_reference_.e;
  if (!(h.z > 0)) return 0;
  const double du = (e.x * h.z - h.x * e.z) / (h.z * h.z);
  const double dv = (e.y * h.z - h.y * e.z) / (h.z * h.z);
  return std::hypot(du, dv);
}

namespace {

// The nearest sample index to t, clamped to [0, n − 1]: std::lround's result wherever the
// clamp lets it show (t > −0.5), without the libm call, which measured a tenth of the
// bicubic read-back. NaN and huge values clamp.
int nearest_index(double t, int n) {
  const double r = std::floor(t + 0.5);
  return r >= n - 1 ? n - 1 : (r >= 0 ? int(r) : 0);
}

}  // namespace

float BackProjection::own_delta(double u, double v) const {
  const int W = reference_->view().width(), H = reference_->view().height();
  return reference_->delta().at(nearest_index(u, W), nearest_index(v, H));
}

bool BackProjection::sees(double x, double y, double u, double v, double tolerance_px) const {
  const float own = own_delta(u, v);
  if (!is_known_delta(own)) return false;
  const Vec3 q = from_reference_.warp(u, v, own);
  if (!(q.z > 0)) return false;
  // The distance compared squared: std::hypot guards against overflow at a cost that
  // measured another tenth of the read-back, and both sides here are pixel distances.
  const double du = q.x / q.z - x, dv = q.y / q.z - y;
  return du * du + dv * dv <= tolerance_px * tolerance_px;
}

}  // namespace stereocast::detail
