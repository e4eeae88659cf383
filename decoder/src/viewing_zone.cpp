#include "stereocast/viewing_zone.h"

#include <cmath>

namespace stereocast {
namespace {

double ease(double c, double lo, double hi, double s) {
  if (c > hi) return hi + s * (1 - std::exp(-(c - hi) / s));
  if (c < lo) return lo - s * (1 - std::exp(-(lo - c) / s));
  return c;
}

}  // namespace

Vec3 ease_into_zone(const Vec3& p, const ViewingZone& z, double s) {
  return {ease(p.x, z.min.x, z.max.x, s), ease(p.y, z.min.y, z.max.y, s),
          ease(p.z, z.min.z, z.max.z, s)};
}

EyePair ease_eyes(const EyePair& eyes, const ViewingZone& zone, const Placement& placement,
                  double ipd_m) {
  const Vec3 mid = placement.to_scene((eyes.left + eyes.right) * 0.5);
  const Vec3 eased = ease_into_zone(mid, zone, ipd_m / placement.scale);
  const Vec3 shift = placement.to_tracker(eased) - placement.to_tracker(mid);
  return {eyes.left + shift, eyes.right + shift};
}

}  // namespace stereocast
