// Ray casting of the primitives, rendering of colour + exact δ, and visibility masks.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>
#include <vector>

#include "stereocast/synth.h"

namespace stereocast::synth {
namespace {

constexpr double kMiss = std::numeric_limits<double>::infinity();

// Each ray_parameter returns the smallest t > 0 at which origin + t·dir meets the shape,
// or kMiss. Rays parallel to a face or tangent to a sphere count as misses.
double ray_parameter(const Rectangle& r, const Vec3& origin, const Vec3& dir) {
  const Vec3 normal = cross(r.axis_u, r.axis_v);
  const double facing = dot(normal, dir);
  if (facing == 0) return kMiss;
  const double t = dot(normal, r.centre - origin) / facing;
  if (!(t > 0)) return kMiss;
  const Vec3 local = origin + t * dir - r.centre;
  const bool inside =
      std::abs(dot(local, r.axis_u)) <= r.half_u && std::abs(dot(local, r.axis_v)) <= r.half_v;
  return inside ? t : kMiss;
}

double ray_parameter(const Box& box, const Vec3& origin, const Vec3& dir) {
  // Slab test in the box's frame: axesᵀ maps world offsets to box coordinates.
  const Mat3 to_box = box.axes.transposed();
  const Vec3 o = to_box * (origin - box.centre);
  const Vec3 d = to_box * dir;
  double t_near = -kMiss, t_far = kMiss;
  for (int i = 0; i < 3; ++i) {
    const double h = box.half_extent[i];
    if (d[i] == 0) {
      if (std::abs(o[i]) > h) return kMiss;
      continue;
    }
    double t0 = (-h - o[i]) / d[i], t1 = (h - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  if (t_near > t_far || !(t_far > 0)) return kMiss;
  return t_near > 0 ? t_near : t_far;
}

double ray_parameter(const Sphere& s, const Vec3& origin, const Vec3& dir) {
  // |o + t·d − c|² = r²: a t² + 2 b t + c = 0, roots in the cancellation-free form.
  const Vec3 oc = origin - s.centre;
  const double a = dot(dir, dir);
  const double b = dot(oc, dir);
  const double c = dot(oc, oc) - s.radius * s.radius;
  const double discriminant = b * b - a * c;
  if (!(discriminant > 0)) return kMiss;
  const double q = -(b + std::copysign(std::sqrt(discriminant), b));
  double t0 = q / a, t1 = c / q;
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > 0) return t0;
  return t1 > 0 ? t1 : kMiss;
}

Vec3 outward_normal(const Rectangle& r, const Vec3&) { return cross(r.axis_u, r.axis_v); }

Vec3 outward_normal(const Box& box, const Vec3& X) {
  // The face whose slab the point is closest to leaving, relative to the box's size.
  const Vec3 p = box.axes.transposed() * (X - box.centre);
  int face = 0;
  double largest = -1;
  for (int i = 0; i < 3; ++i) {
    const double reach = std::abs(p[i]) / box.half_extent[i];
    if (reach > largest) largest = reach, face = i;
  }
  return box.axes.col(face) * (p[face] < 0 ? -1.0 : 1.0);
}

Vec3 outward_normal(const Sphere& s, const Vec3& X) { return normalized(X - s.centre); }

std::uint8_t to_byte(double value) {
  return static_cast<std::uint8_t>(std::clamp(value, 0.0, 1.0) * 255.0 + 0.5);
}

bool projects_inside(const View& view, const View::Projection& p) {
  return p.in_front && p.x >= -0.5 && p.x < view.width() - 0.5 && p.y >= -0.5 &&
         p.y < view.height() - 0.5;
}

// Whether what desired's ray `dir` sees (its hit, or the point at infinity along it) is
// seen by `reference`.
bool seen_by(const Scene& scene, const std::optional<Hit>& hit, const Vec3& dir,
             const View& reference) {
  constexpr double kRelativeTolerance = 1e-6;
  if (!hit) {
    const Vec3 xh = reference.P_inverse() * dir;  // direction in reference's pixel frame
    if (!(xh.z > 0)) return false;
    const View::Projection at_infinity{xh.x / xh.z, xh.y / xh.z, 0, true};
    return projects_inside(reference, at_infinity) &&
           !intersect(scene, reference.C(), dir).has_value();
  }
  if (!projects_inside(reference, reference.project(hit->point))) return false;
  // Along toward = X − C_ref, X is at t = 1: anything hit clearly before it occludes it.
  const Vec3 toward = hit->point - reference.C();
  return !intersect(scene, reference.C(), toward, 1 - kRelativeTolerance).has_value();
}

// Runs row(y) for every y in [0, height) on a few threads. Rows are independent, so the
// result does not depend on how they are split.
template <typename RowFunction>
void for_each_row(int height, const RowFunction& row) {
  const int threads = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 8);
  std::vector<std::thread> workers;
  for (int first = 1; first < threads; ++first) {
    workers.emplace_back([&row, first, threads, height] {
      for (int y = first; y < height; y += threads) row(y);
    });
  }
  for (int y = 0; y < height; y += threads) row(y);
  for (std::thread& worker : workers) worker.join();
}

// Whether no texture wave of `texture` advances more than a quarter cycle from a to b.
bool resolved_step(const SolidTexture& texture, const Vec3& a, const Vec3& b) {
  const Vec3 step = b - a;
  for (const Wave& wave : texture.waves)
    if (std::abs(dot(wave.frequency, step)) > 0.25) return false;
  return true;
}

}  // namespace

std::optional<Hit> intersect(const Scene& scene, const Vec3& origin, const Vec3& dir,
                             double t_max) {
  double nearest = t_max;
  int nearest_surface = -1;
  for (std::size_t i = 0; i < scene.surfaces.size(); ++i) {
    const double t =
        std::visit([&](const auto& shape) { return ray_parameter(shape, origin, dir); },
                   scene.surfaces[i].shape);
    if (t < nearest) nearest = t, nearest_surface = static_cast<int>(i);
  }
  if (nearest_surface < 0) return std::nullopt;
  Hit hit;
  hit.t = nearest;
  hit.point = origin + nearest * dir;
  hit.surface = nearest_surface;
  hit.normal = std::visit([&](const auto& shape) { return outward_normal(shape, hit.point); },
                          scene.surfaces[nearest_surface].shape);
  return hit;
}

Rendering render(const Scene& scene, const View& view) {
  const int w = view.width(), h = view.height();
  Rendering out{Image(w, h, 3), DeltaMap(w, h, 1, 0.0f), Plane<int>(w, h, 1, -1)};
  for_each_row(h, [&](int y) {
    std::uint8_t* rgb = out.colour.row(y);
    for (int x = 0; x < w; ++x, rgb += 3) {
      const std::optional<Hit> hit = intersect(scene, view.C(), view.ray(x, y));
      const Colour c = hit ? shade(scene, *hit) : scene.sky;
      rgb[0] = to_byte(c.r), rgb[1] = to_byte(c.g), rgb[2] = to_byte(c.b);
      if (hit) {
        out.delta.at(x, y) = static_cast<float>(1.0 / hit->t);
        out.surface.at(x, y) = hit->surface;
      }
    }
  });
  return out;
}

Rendering render_behind(const Scene& scene, const View& view) {
  const int w = view.width(), h = view.height();
  Rendering out{Image(w, h, 3), DeltaMap(w, h, 1, kUnknownDelta), Plane<int>(w, h, 1, -1)};
  for_each_row(h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const Vec3 d = view.ray(x, y);
      std::optional<Hit> hit = intersect(scene, view.C(), d);
      if (!hit) continue;
      const int visible = hit->surface;
      double t = hit->t;
      // Past the visible surface's own far side (a box's back, a sphere's far half).
      while (hit && hit->surface == visible) {
        hit = intersect(scene, hit->point + d * 1e-6, d);
        if (hit) t += hit->t + 1e-6;
      }
      if (!hit) continue;
      const Colour c = shade(scene, *hit);
      std::uint8_t* rgb = &out.colour.at(x, y);
      rgb[0] = to_byte(c.r), rgb[1] = to_byte(c.g), rgb[2] = to_byte(c.b);
      out.delta.at(x, y) = static_cast<float>(1.0 / t);
      out.surface.at(x, y) = hit->surface;
    }
  });
  return out;
}

Mask visible_from(const Scene& scene, const View& desired, const View& reference) {
  Mask mask(desired.width(), desired.height(), 1, 0);
  for_each_row(desired.height(), [&](int y) {
    for (int x = 0; x < desired.width(); ++x) {
      const Vec3 dir = desired.ray(x, y);
      const std::optional<Hit> hit = intersect(scene, desired.C(), dir);
      mask.at(x, y) = seen_by(scene, hit, dir, reference) ? 1 : 0;
    }
  });
  return mask;
}

Mask resolved_pixels(const Scene& scene, const View& view, const Rendering& rendering) {
  const int w = view.width(), h = view.height();
  assert(rendering.surface.width() == w && rendering.surface.height() == h);
  Mask mask(w, h, 1, 0);
  const auto point = [&](int x, int y) { return view.point_at(x, y, rendering.delta.at(x, y)); };
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      const int surface = rendering.surface.at(x, y);
      if (surface < 0 || scene.surfaces[surface].photo) continue;
      bool one_surface = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          one_surface = one_surface && rendering.surface.at(x + dx, y + dy) == surface;
      if (!one_surface) continue;
      const SolidTexture& texture = scene.surfaces[surface].texture;
      const Vec3 X = point(x, y);
      mask.at(x, y) = resolved_step(texture, X, point(x - 1, y)) &&
                      resolved_step(texture, X, point(x + 1, y)) &&
                      resolved_step(texture, X, point(x, y - 1)) &&
                      resolved_step(texture, X, point(x, y + 1));
    }
  }
  return mask;
}

}  // namespace stereocast::synth
