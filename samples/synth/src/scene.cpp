// Primitive constructors, the named scenes and their reference rig.
//
// Scene units are arbitrary; the default rig looks along +z from the origin (x right,
// y down, so the floor is at positive y). Texture wavelengths are chosen per surface from
// its distance and slant so that, seen by the default rig at 480 px width, every texture
// period spans at least about 4 pixels.
#include <array>
#include <cassert>
#include <cmath>
#include <numbers>

#include "stereocast/synth.h"

namespace stereocast::synth {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

Surface textured(Shape shape, std::uint64_t seed, Colour base, double shortest, double longest,
                 Vec3 stretch = {1, 1, 1}) {
  TextureSpec spec;
  spec.seed = seed;
  spec.base = base;
  spec.shortest_wavelength = shortest;
  spec.longest_wavelength = longest;
  spec.stretch = stretch;
  return {std::move(shape), make_texture(spec)};
}

// A wall facing the cameras at depth z, far larger than any default view's footprint.
Surface back_wall(double z, std::uint64_t seed) {
  return textured(make_rectangle({0.2, -1.0, z}, Mat3::identity(), 11.0, 9.0), seed,
                  {0.62, 0.55, 0.45}, 0.16, 5.0);
}

// A floor from (·, y_near, −2) to (·, y_far, z_far) (y points down: y_far < y_near rises
// toward the back). Seen at grazing angles, its texture is stretched along z.
Surface slanted_floor(double y_near, double y_far, double z_far, std::uint64_t seed) {
  const Vec3 near_edge{0.2, y_near, -2.0}, far_edge{0.2, y_far, z_far};
  const Vec3 along = far_edge - near_edge;
  const double tilt = std::atan2(-along.y, along.z);  // > 0 when it rises
  const Mat3 lie_flat = rotation({1, 0, 0}, 90 * kDegree + tilt);
  return textured(make_rectangle((near_edge + far_edge) / 2, lie_flat, 11.0, norm(along) / 2), seed,
                  {0.45, 0.5, 0.55}, 0.35, 6.0, {1, 1, 2.5});
}

Scene boxes_scene() {
  Scene scene;
  scene.name = "boxes";
  scene.surfaces.push_back(back_wall(11.0, 101));
  scene.surfaces.push_back(slanted_floor(1.6, 1.1, 11.0, 102));
  scene.surfaces.push_back(textured(axis_aligned_box({-2.7, -0.3, 6.0}, {-1.2, 1.6, 7.4}), 103,
                                    {0.7, 0.35, 0.3}, 0.2, 3.0));
  Box turned{{1.9, 0.5, 8.0},
             rotation({0, 1, 0}, 35 * kDegree) * rotation({1, 0, 0}, 10 * kDegree),
             {0.8, 0.8, 0.8}};
  scene.surfaces.push_back(textured(turned, 104, {0.35, 0.6, 0.35}, 0.25, 3.0));
  scene.surfaces.push_back(
      textured(Sphere{{0.3, 0.35, 4.5}, 0.75}, 105, {0.4, 0.45, 0.7}, 0.1, 2.0));
  Box tumbling{{-1.0, -1.0, 3.6}, rotation({1, 1, 0}, 45 * kDegree), {0.25, 0.25, 0.25}};
  scene.surfaces.push_back(textured(tumbling, 106, {0.75, 0.65, 0.3}, 0.1, 1.0));
  return scene;
}

Scene slanted_scene() {
  Scene scene;
  scene.name = "slanted";
  // The background itself is slanted: 8.5 units deep on the left, about 12 on the right.
  scene.surfaces.push_back(
      textured(make_rectangle({0.2, -0.5, 10.0}, rotation({0, 1, 0}, -20 * kDegree), 13.0, 10.0),
               201, {0.6, 0.55, 0.5}, 0.18, 5.0));
  scene.surfaces.push_back(
      textured(make_rectangle({-1.6, 0.2, 6.5}, rotation({1, 0, 0}, -40 * kDegree), 1.6, 2.2), 202,
               {0.65, 0.4, 0.35}, 0.14, 3.0));
  scene.surfaces.push_back(
      textured(make_rectangle({1.7, -0.6, 5.2}, rotation({1, 1, 0}, 50 * kDegree), 1.3, 1.0), 203,
               {0.35, 0.55, 0.6}, 0.12, 3.0));
  scene.surfaces.push_back(
      textured(make_rectangle({-0.2, 1.0, 4.2}, rotation({0, 1, 0}, 60 * kDegree), 0.9, 0.5), 204,
               {0.7, 0.65, 0.35}, 0.14, 2.0));
  scene.surfaces.push_back(
      textured(make_rectangle({0.6, -1.7, 7.8},
                              rotation({0, 0, 1}, 25 * kDegree) * rotation({1, 0, 0}, 30 * kDegree),
                              1.8, 0.6),
               205, {0.45, 0.6, 0.4}, 0.14, 3.0));
  return scene;
}

Scene occluders_scene() {
  Scene scene;
  scene.name = "occluders";
  scene.surfaces.push_back(back_wall(11.7, 301));
  scene.surfaces.push_back(slanted_floor(1.6, 1.6, 11.7, 302));
  // Thin posts close to the cameras: each leaves a disocclusion wider than itself.
  constexpr std::array<Vec3, 4> kPostFeet{
      {{-1.8, 1.6, 3.6}, {-0.6, 1.6, 4.3}, {0.9, 1.6, 5.0}, {2.0, 1.6, 6.5}}};
  for (std::size_t i = 0; i < kPostFeet.size(); ++i) {
    const Vec3 foot = kPostFeet[i];
    scene.surfaces.push_back(textured(axis_aligned_box({foot.x - 0.08, -2.6, foot.z - 0.08},
                                                       {foot.x + 0.08, foot.y, foot.z + 0.08}),
                                      303 + i, {0.7, 0.4 + 0.1 * double(i), 0.3}, 0.06, 1.5));
  }
  Box leaning{{-2.3, -0.4, 5.5}, rotation({0, 0, 1}, 15 * kDegree), {0.1, 2.2, 0.1}};
  scene.surfaces.push_back(textured(leaning, 310, {0.3, 0.5, 0.7}, 0.08, 1.5));
  scene.surfaces.push_back(
      textured(Sphere{{0.2, -0.5, 3.85}, 0.5}, 311, {0.4, 0.65, 0.45}, 0.06, 1.5));
  return scene;
}

}  // namespace

Mat3 rotation(const Vec3& axis, double angle_rad) {
  // Rodrigues: R = cos θ·I + sin θ·[k]ₓ + (1 − cos θ)·k kᵀ.
  const Vec3 k = normalized(axis);
  const double c = std::cos(angle_rad), s = std::sin(angle_rad), v = 1 - c;
  return Mat3::from_rows({c + v * k.x * k.x, v * k.x * k.y - s * k.z, v * k.x * k.z + s * k.y},
                         {v * k.y * k.x + s * k.z, c + v * k.y * k.y, v * k.y * k.z - s * k.x},
                         {v * k.z * k.x - s * k.y, v * k.z * k.y + s * k.x, c + v * k.z * k.z});
}

Rectangle make_rectangle(const Vec3& centre, const Mat3& orientation, double half_u,
                         double half_v) {
  return {centre, orientation.col(0), orientation.col(1), half_u, half_v};
}

Box axis_aligned_box(const Vec3& low, const Vec3& high) {
  return {(low + high) / 2, Mat3::identity(), (high - low) / 2};
}

std::vector<std::string> scene_names() { return {"boxes", "slanted", "occluders"}; }

Result<Scene> make_scene(std::string_view name) {
  if (name == "boxes") return boxes_scene();
  if (name == "slanted") return slanted_scene();
  if (name == "occluders") return occluders_scene();
  std::string valid;
  for (const std::string& known : scene_names()) valid += (valid.empty() ? "" : ", ") + known;
  return Status(ErrorCode::kInvalidArgument,
                "unknown scene '" + std::string(name) + "'; valid scenes: " + valid);
}

Rig default_rig(const Scene& scene, int width, int height) {
  assert(width > 0 && height > 0);
  const double focal = width;
  return {View::pinhole(width, height, focal, {0, 0, 0}).value(),
          View::pinhole(width, height, focal, {scene.baseline, 0, 0}).value()};
}

}  // namespace stereocast::synth
