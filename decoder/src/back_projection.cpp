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

float BackProjection::own_delta(double u, double v) const {
  const int W = reference_->view().width(), H = reference_->view().height();
  const int ru = std::clamp(int(std::lround(u)), 0, W - 1);
  const int rv = std::clamp(int(std::lround(v)), 0, H - 1);
  return reference_->delta().at(ru, rv);
}

bool BackProjection::sees(double x, double y, double u, double v, double tolerance_px) const {
  const float own = own_delta(u, v);
  if (!is_known_delta(own)) return false;
  const Vec3 q = from_reference_.warp(u, v, own);
  if (!(q.z > 0)) return false;
  return std::hypot(q.x / q.z - x, q.y / q.z - y) <= tolerance_px;
}

}  // namespace stereocast::detail
