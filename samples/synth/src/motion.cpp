// Rigid motions of surfaces, with their textures carried along.
#include <cmath>
#include <numbers>
#include <variant>

#include "stereocast/synth_sequence.h"

namespace stereocast::synth {
namespace {

Vec3 apply(const RigidTransform& t, const Vec3& X) { return t.rotation * X + t.translation; }

Shape moved(const Rectangle& r, const RigidTransform& t) {
  Rectangle out = r;
  out.centre = apply(t, r.centre);
  out.axis_u = t.rotation * r.axis_u;
  out.axis_v = t.rotation * r.axis_v;
  return out;
}

Shape moved(const Box& box, const RigidTransform& t) {
  Box out = box;
  out.centre = apply(t, box.centre);
  out.axes = t.rotation * box.axes;
  return out;
}

Shape moved(const Sphere& s, const RigidTransform& t) {
  Sphere out = s;
  out.centre = apply(t, s.centre);
  return out;
}

// The texture that shows at Q·X + t what `texture` shows at X: each wave
// sin(2π f·X + φ) = sin(2π (Q f)·(Q X + t) + φ − 2π (Q f)·t), as Q is a rotation.
SolidTexture moved(const SolidTexture& texture, const RigidTransform& t) {
  SolidTexture out = texture;
  for (Wave& wave : out.waves) {
    wave.frequency = t.rotation * wave.frequency;
    wave.phase -= 2 * std::numbers::pi * dot(wave.frequency, t.translation);
  }
  return out;
}

}  // namespace

RigidTransform motion_at(const Motion& motion, std::int64_t frame) {
  const double f = static_cast<double>(frame);
  const double cycle = 2 * std::numbers::pi * f / motion.period;
  const Vec3 sway{motion.sway.x * std::sin(cycle + motion.phase.x),
                  motion.sway.y * std::sin(cycle + motion.phase.y),
                  motion.sway.z * std::sin(cycle + motion.phase.z)};
  RigidTransform t;
  t.rotation =
      rotation(motion.axis, motion.spin * f + motion.swing * std::sin(cycle + motion.swing_phase));
  // Turn about the pivot, then carry the pivot along its sway.
  t.translation = motion.pivot + sway - t.rotation * motion.pivot;
  return t;
}

Surface moved(const Surface& surface, const RigidTransform& transform) {
  Surface out;
  out.shape = std::visit([&](const auto& shape) { return moved(shape, transform); }, surface.shape);
  out.texture = moved(surface.texture, transform);
  if (surface.photo) {
    out.photo = surface.photo;
    out.photo->origin = apply(transform, surface.photo->origin);
    out.photo->axes = transform.rotation * surface.photo->axes;
  }
  return out;
}

}  // namespace stereocast::synth
