// The plain definitions of the point and splat rows (row_kernels.h). The painting of the
// point and splat warps in occlusion-compatible order is shared with the fast set
// (warp_points_fast.cpp).
#include <algorithm>
#include <cmath>

#include "warp_kernels.h"

namespace stereocast::detail::plain {
namespace {

// The warped position of one reference sample in the desired image.
struct WarpedSample {
  double u, v;        // desired pixel coordinates
  double inv_w;       // 1 / w'
  float delta_prime;  // δ / w'
};

// Warps sample (x, row) with the row's A·(0, y, 1) precomputed. False when δ is unknown or the
// point is not in front of the desired view (w' <= 0), which drops it.
inline bool warp_sample(const WarpPlan& plan, const Vec3& row_term, int x, float delta,
                        WarpedSample& s) {
  if (!is_known_delta(delta)) return false;
  const double xd = x;
  const double hx = row_term.x + xd * plan.A(0, 0) + delta * plan.e.x;
  const double hy = row_term.y + xd * plan.A(1, 0) + delta * plan.e.y;
  const double hw = row_term.z + xd * plan.A(2, 0) + delta * plan.e.z;
  if (!(hw > 0)) return false;
  s.inv_w = 1.0 / hw;
  s.u = hx * s.inv_w;
  s.v = hy * s.inv_w;
  s.delta_prime = static_cast<float>(delta * s.inv_w);
  return true;
}

inline Vec3 row_term(const WarpPlan& plan, int y) { return plan.A.col(1) * y + plan.A.col(2); }

// Pixel centres p with p in (c − half, c + half], clipped to [0, n − 1]. With half = 0.5 this
// is the one pixel floor(c + 0.5), the point splat's pixel. False when empty.
inline bool covered_range(double c, double half, int n, int& lo, int& hi) {
  if (!(c - half < n - 0.5) || !(c + half >= -0.5)) return false;  // also rejects NaN
  lo = std::max(0, static_cast<int>(std::floor(c - half)) + 1);
  hi = std::min(n - 1, static_cast<int>(std::floor(c + half)));
  return lo <= hi;
}

}  // namespace

// The plain twins of the point and splat rows (row_kernels.h), one sample at a time: the
// point row is point_target itself, as the fast row vectorises it; the splat row takes its box
// from the local Jacobian in double precision.
void warp_point_row(const WarpPlan& plan, int y, const float* delta_row, int n, int W, int H,
                    std::int32_t* pixel, float* delta_prime) {
  const RowWarp row(plan, y);
  for (int x = 0; x < n; ++x) pixel[x] = point_target(row, x, delta_row[x], W, H, delta_prime[x]);
}

void warp_splat_row(const WarpPlan& plan, int y, float max_half, const float* delta_row, int n,
                    int W, int H, std::int32_t* first, std::int32_t* columns, std::int32_t* rows,
                    float* delta_prime) {
  const Vec3 a0 = plan.A.col(0), a1 = plan.A.col(1), rt = row_term(plan, y);
  for (int x = 0; x < n; ++x) {
    first[x] = -1;
    columns[x] = rows[x] = 0;
    delta_prime[x] = kUnknownDelta;
    WarpedSample s;
    if (!warp_sample(plan, rt, x, delta_row[x], s)) continue;
    // The local Jacobian ∂(u, v)/∂(x, y) at constant δ; the box bounds the image of the
    // sample's unit footprint, so neighbouring splats meet without cracks.
    const double du_dx = (a0.x - s.u * a0.z) * s.inv_w, du_dy = (a1.x - s.u * a1.z) * s.inv_w;
    const double dv_dx = (a0.y - s.v * a0.z) * s.inv_w, dv_dy = (a1.y - s.v * a1.z) * s.inv_w;
    const double half_u =
        std::min<double>(max_half, 0.5 * std::max(1.0, std::abs(du_dx) + std::abs(du_dy)));
    const double half_v =
        std::min<double>(max_half, 0.5 * std::max(1.0, std::abs(dv_dx) + std::abs(dv_dy)));
    int x0, x1, y0, y1;
    if (!covered_range(s.u, half_u, W, x0, x1) || !covered_range(s.v, half_v, H, y0, y1)) continue;
    first[x] = y0 * W + x0;
    columns[x] = x1 - x0 + 1;
    rows[x] = y1 - y0 + 1;
    delta_prime[x] = s.delta_prime;
  }
}

}  // namespace stereocast::detail::plain
