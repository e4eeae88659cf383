// Synthetic sequences: the named scenes with moving objects (and optionally a moving rig),
// rendered frame by frame with exact δ, to measure video coding on.
//
// Every pose is a function of the frame index alone, never of time or of earlier frames:
// any frame renders on its own, a frame is always the same picture, and the frame rate only
// names the frames' times. Paths are smooth (sinusoids and steady spins), so consecutive
// frames are as coherent as real video's. Moving surfaces carry their textures with them
// (a texture is fixed to its surface, not to the world), so nothing swims. Each frame is an
// ordinary Scene: render() gives it exact δ, as for any scene.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stereocast/image.h"
#include "stereocast/rig_file.h"
#include "stereocast/status.h"
#include "stereocast/synth.h"

namespace stereocast::synth {

// More frames than an hour of 25 fps video is surely a typing mistake.
inline constexpr std::int64_t kMaxSequenceFrames = 100000;

// X ↦ rotation·X + translation.
struct RigidTransform {
  Mat3 rotation = Mat3::identity();
  Vec3 translation;
};

// A rigid motion in frames f: a turn about `axis` through `pivot` by
// spin·f + swing·sin(2π·f / period + swing_phase) (a steady spin, a swing to and fro, or
// both), then a sway of the pivot by sway_i · sin(2π·f / period + phase_i) along world axis
// i (x lateral, z in depth; different phases make elliptic paths).
struct Motion {
  Vec3 pivot;
  Vec3 axis{0, 1, 0};  // non-zero
  double spin = 0;     // radians per frame
  double swing = 0;    // radians
  double swing_phase = 0;
  Vec3 sway;            // scene units
  Vec3 phase;           // radians, per axis
  double period = 100;  // frames, > 0
};

RigidTransform motion_at(const Motion& motion, std::int64_t frame);

// The surface moved by `transform`: its shape, and its texture or photo with it, so that the
// moved surface shows at transform(X) exactly the colour the original shows at X.
Surface moved(const Surface& surface, const RigidTransform& transform);

struct Sequence {
  // The scene at rest: its surfaces before their motions (which need not be the identity at
  // frame 0).
  Scene scene;
  // One entry per surface of `scene`; nullopt for a surface that never moves.
  std::vector<std::optional<Motion>> motions;
  // The rig's motion, applied to the default rig (synth.h) as a whole; nullopt: static.
  std::optional<Motion> rig_motion;
};

// The names make_sequence accepts: scene_names(), then "photo" (the boxes scene's geometry
// and motion with photographs for textures).
std::vector<std::string> sequence_scene_names();

struct SequenceOptions {
  bool rig_motion = false;
  // For "photo" (at least one, and only for it): assigned to the surfaces in turn.
  std::vector<Image> photos;
  // The width the sequence will be rendered at: photos are scaled so that one photo pixel
  // covers about one image pixel at each surface's depth (magnified, they would be blurred
  // and code unrealistically cheaply).
  int width = 480;
};

// The named scene with its objects in motion (lateral and in depth, some spinning); the
// background stays. kInvalidArgument for an unknown name (listing the valid ones), "photo"
// without photos, photos for another scene, an empty or non-RGB photo, or width < 1.
Result<Sequence> make_sequence(std::string_view name, const SequenceOptions& options);

// Textures every surface of `scene` with `photos` in turn (surface i gets photos[i % n]),
// fixed to the surface's own frame and scaled to about one photo pixel per image pixel at
// the surface's depth from the default rig rendered at `width`. Preconditions: photos not
// empty, each non-empty 3-channel; width >= 1.
void apply_photos(Scene& scene, const std::vector<Image>& photos, int width);

// The scene at `frame` (>= 0): every moving surface moved by its motion at that frame.
Scene scene_at(const Sequence& sequence, std::int64_t frame);

// The rig at `frame`: cameras "left" and "right" in the K, R, C form (K as the default rig's:
// focal = width, principal point at the image centre), the left one at the rig motion's
// transform of the origin, the right one `baseline` along the rig's own x axis.
Result<std::vector<RigCamera>> rig_at(const Sequence& sequence, std::int64_t frame, int width,
                                      int height);

}  // namespace stereocast::synth
