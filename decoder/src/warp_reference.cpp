// The plain definition of a warp: full re-projection of every sample and a Z-buffer.
// Deliberately independent of WarpPlan and OcclusionOrder, so tests can check them against it.
#include <cmath>

#include "warp_kernels.h"

namespace stereocast {

WarpedImage warp_reference_zbuffer(const Reference& reference, const View& desired) {
  WarpedImage out;
  out.reset(desired.width(), desired.height());
  const View& ref = reference.view();
  for (int y = 0; y < ref.height(); ++y) {
    for (int x = 0; x < ref.width(); ++x) {
      const float delta = reference.delta().at(x, y);
      if (!is_known_delta(delta)) continue;
      // x̄' up to the positive factor 1/δ: P'⁻¹·(X − C') with X = C + d/δ, multiplied by δ so
      // that points at infinity (δ = 0) need no special case.
      const Vec3 d = ref.ray(x, y);
      const Vec3 xh = desired.P_inverse() * (d + (ref.C() - desired.C()) * delta);
      if (!(xh.z > 0)) continue;
      const double u = xh.x / xh.z, v = xh.y / xh.z;
      if (!(u >= -0.5 && u < desired.width() - 0.5 && v >= -0.5 && v < desired.height() - 0.5))
        continue;
      const int px = static_cast<int>(std::floor(u + 0.5));
      const int py = static_cast<int>(std::floor(v + 0.5));
      const float delta_prime = static_cast<float>(delta / xh.z);
      if (!out.holes.at(px, py) && !(delta_prime > out.delta.at(px, py))) continue;
      detail::paint_pixel(out, px, py, &reference.colour().at(x, y), delta_prime);
    }
  }
  return out;
}

}  // namespace stereocast
