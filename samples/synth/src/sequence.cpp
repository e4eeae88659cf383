// The named sequences: which surfaces move, along which paths, and the rig's own motion.
//
// Speeds are those of ordinary video: at 480 px width the fastest object crosses a few pixels
// per frame (about four times that at 1080p), spins take minutes per turn at 25 fps, and
// every path is periodic, so objects stay in view however long the sequence. Nothing comes
// nearer than about 2.7 units to the rig, and the backgrounds still fill its views.
#include <cassert>
#include <memory>
#include <numbers>
#include <utility>

#include "stereocast/synth_sequence.h"

namespace stereocast::synth {
namespace {

constexpr double kQuarter = std::numbers::pi / 2;

Vec3 centre_of(const Shape& shape) {
  return std::visit([](const auto& s) { return s.centre; }, shape);
}

// A motion about the surface's own centre.
Motion about(const Surface& surface, Vec3 sway, Vec3 phase, double period, Vec3 axis = {0, 1, 0},
             double spin = 0) {
  Motion m;
  m.pivot = centre_of(surface.shape);
  m.sway = sway;
  m.phase = phase;
  m.period = period;
  m.axis = axis;
  m.spin = spin;
  return m;
}

// Surface indices follow scene.cpp's construction order; the backgrounds (wall, floor)
// never move.
std::vector<std::optional<Motion>> boxes_motions(const Scene& s) {
  std::vector<std::optional<Motion>> m(s.surfaces.size());
  m[2] = about(s.surfaces[2], {0.6, 0, 0.8}, {0, 0, kQuarter}, 120, {0, 1, 0}, 0.004);
  m[3] = about(s.surfaces[3], {0.3, 0, 1.2}, {kQuarter, 0, 0}, 150, {0, 1, 0}, 0.01);
  m[4] = about(s.surfaces[4], {0.8, 0, 0.5}, {0, 0, kQuarter}, 120, {0.2, 1, 0}, 0.02);
  m[5] = about(s.surfaces[5], {0.3, 0.3, 0.4}, {0, kQuarter, 1.0}, 80, {1, 1, 0}, 0.03);
  return m;
}

std::vector<std::optional<Motion>> slanted_motions(const Scene& s) {
  std::vector<std::optional<Motion>> m(s.surfaces.size());
  m[1] = about(s.surfaces[1], {0.5, 0, 0.8}, {0, 0, kQuarter}, 110, {0, 1, 0}, 0.006);
  m[2] = about(s.surfaces[2], {0.3, 0, 1.0}, {kQuarter, 0, 0}, 140, {0, 0, 1}, 0.01);
  m[3] = about(s.surfaces[3], {0.7, 0, 0.3}, {0, 0, kQuarter}, 100);
  m[4] = about(s.surfaces[4], {0.4, 0, 0.6}, {1.0, 0, 0}, 160, {0, 0, 1}, 0.005);
  return m;
}

std::vector<std::optional<Motion>> occluders_motions(const Scene& s) {
  std::vector<std::optional<Motion>> m(s.surfaces.size());
  // The posts walk to and fro like passers-by, out of step with each other.
  for (std::size_t i = 2; i < 6; ++i) {
    const double step = static_cast<double>(i);
    m[i] = about(s.surfaces[i], {0.5, 0, 0.5}, {step, 0, step + kQuarter}, 130);
  }
  m[6] = about(s.surfaces[6], {0.2, 0, 0.8}, {0, 0, kQuarter}, 150);
  m[7] = about(s.surfaces[7], {0.6, 0, 0.6}, {0, 0, kQuarter}, 100, {0.3, 1, 0}, 0.02);
  return m;
}

// A hand-held camera's drift: sideways, a dolly in depth, a little bob and a pan to and
// fro, about the rig's centre.
Motion rig_drift(const Scene& scene) {
  Motion m;
  m.pivot = {scene.baseline / 2, 0, 0};
  m.sway = {0.3, 0.05, 0.4};
  m.phase = {0, 1.0, kQuarter};
  m.period = 200;
  m.axis = {0, 1, 0};
  m.swing = 3 * std::numbers::pi / 180;
  m.swing_phase = 2.0;
  return m;
}

}  // namespace

std::vector<std::string> sequence_scene_names() {
  std::vector<std::string> names = scene_names();
  names.push_back("photo");
  return names;
}

void apply_photos(Scene& scene, const std::vector<Image>& photos, int width) {
  assert(!photos.empty() && width >= 1);
  std::vector<std::shared_ptr<const Image>> shared;
  for (const Image& photo : photos) {
    assert(!photo.empty() && photo.channels() == 3);
    shared.push_back(std::make_shared<const Image>(photo));
  }
  for (std::size_t i = 0; i < scene.surfaces.size(); ++i) {
    Surface& surface = scene.surfaces[i];
    PhotoTexture photo;
    photo.image = shared[i % shared.size()];
    photo.origin = centre_of(surface.shape);
    if (const auto* r = std::get_if<Rectangle>(&surface.shape))
      photo.axes = Mat3::from_columns(r->axis_u, r->axis_v, cross(r->axis_u, r->axis_v));
    else if (const auto* box = std::get_if<Box>(&surface.shape))
      photo.axes = box->axes;
    // The default rig's focal length is `width` pixels: at depth z a pixel spans z / width.
    const double depth = std::max(1.0, photo.origin.z);
    photo.texel = depth / width;
    surface.photo = std::move(photo);
  }
}

Result<Sequence> make_sequence(std::string_view name, const SequenceOptions& options) {
  if (options.width < 1)
    return Status(ErrorCode::kInvalidArgument,
                  "sequence width must be positive, got " + std::to_string(options.width));
  const bool photo = name == "photo";
  if (photo && options.photos.empty())
    return Status(ErrorCode::kInvalidArgument, "the photo scene needs at least one photograph");
  if (!photo && !options.photos.empty())
    return Status(ErrorCode::kInvalidArgument,
                  "photographs texture the photo scene only, not '" + std::string(name) + "'");
  for (const Image& image : options.photos)
    if (image.empty() || image.channels() != 3)
      return Status(ErrorCode::kInvalidArgument, "a photograph must be a non-empty RGB image");

  Sequence sequence;
  if (photo) {
    STEREOCAST_ASSIGN_OR_RETURN(sequence.scene, make_scene("boxes"));
    sequence.scene.name = "photo";
    apply_photos(sequence.scene, options.photos, options.width);
    sequence.motions = boxes_motions(sequence.scene);
  } else {
    Result<Scene> scene = make_scene(name);
    if (!scene.ok()) {
      std::string valid;
      for (const std::string& known : sequence_scene_names())
        valid += (valid.empty() ? "" : ", ") + known;
      return Status(ErrorCode::kInvalidArgument,
                    "unknown scene '" + std::string(name) + "'; valid scenes: " + valid);
    }
    sequence.scene = std::move(scene).value();
    if (name == "boxes") sequence.motions = boxes_motions(sequence.scene);
    if (name == "slanted") sequence.motions = slanted_motions(sequence.scene);
    if (name == "occluders") sequence.motions = occluders_motions(sequence.scene);
  }
  assert(sequence.motions.size() == sequence.scene.surfaces.size());
  if (options.rig_motion) sequence.rig_motion = rig_drift(sequence.scene);
  return sequence;
}

Scene scene_at(const Sequence& sequence, std::int64_t frame) {
  assert(frame >= 0 && sequence.motions.size() == sequence.scene.surfaces.size());
  Scene scene = sequence.scene;
  for (std::size_t i = 0; i < scene.surfaces.size(); ++i)
    if (const std::optional<Motion>& motion = sequence.motions[i])
      scene.surfaces[i] = moved(sequence.scene.surfaces[i], motion_at(*motion, frame));
  return scene;
}

Result<std::vector<RigCamera>> rig_at(const Sequence& sequence, std::int64_t frame, int width,
                                      int height) {
  const RigidTransform pose =
      sequence.rig_motion ? motion_at(*sequence.rig_motion, frame) : RigidTransform{};
  const double w = width, h = height;
  const Mat3 K = Mat3::from_rows({w, 0, (w - 1) / 2}, {0, w, (h - 1) / 2}, {0, 0, 1});
  // pose.rotation turns the rig's axes into the world's; R maps world to camera.
  const Mat3 R = pose.rotation.transposed();
  const Vec3 left_centre = pose.translation;
  const Vec3 right_centre = left_centre + sequence.scene.baseline * pose.rotation.col(0);
  std::vector<RigCamera> cameras;
  for (const auto& [name, C] : {std::pair{"left", left_centre}, std::pair{"right", right_centre}}) {
    STEREOCAST_ASSIGN_OR_RETURN(View view, View::from_krc(K, R, C, width, height));
    cameras.push_back({name, std::move(view), K, R});
  }
  return cameras;
}

}  // namespace stereocast::synth
