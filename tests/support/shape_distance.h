// Geometry checks the synthetic-scene tests share.
#pragma once

#include <algorithm>
#include <cmath>
#include <variant>

#include "stereocast/synth.h"

namespace stereocast::testing {

// How far X is from the boundary of `shape` (0 for a point on it).
inline double distance_to_surface(const synth::Shape& shape, const Vec3& X) {
  if (const auto* r = std::get_if<synth::Rectangle>(&shape))
    return std::abs(dot(cross(r->axis_u, r->axis_v), X - r->centre));
  if (const auto* s = std::get_if<synth::Sphere>(&shape))
    return std::abs(norm(X - s->centre) - s->radius);
  const synth::Box& box = std::get<synth::Box>(shape);
  const Vec3 p = box.axes.transposed() * (X - box.centre);
  double outside = -1e300;
  for (int i = 0; i < 3; ++i) outside = std::max(outside, std::abs(p[i]) - box.half_extent[i]);
  return std::abs(outside);
}

}  // namespace stereocast::testing
