// Synthetic sequences are what video coding is measured on: their frames must move like
// video (smoothly, a little per frame, laterally and in depth), each frame must be an
// ordinary scene with exact δ, what does not move must render identically, and the photo
// scene must show the photographs it is given.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/shape_distance.h"
#include "stereocast/image_io.h"
#include "stereocast/synth_sequence.h"

namespace stereocast::synth {
namespace {

constexpr int kWidth = 160, kHeight = 120;

Sequence sequence_of(const std::string& name, bool rig_motion = false) {
  SequenceOptions options;
  options.rig_motion = rig_motion;
  options.width = kWidth;
  return make_sequence(name, options).value();
}

Rendering render_left(const Sequence& sequence, std::int64_t frame) {
  const std::vector<RigCamera> rig = rig_at(sequence, frame, kWidth, kHeight).value();
  return render(scene_at(sequence, frame), rig[0].view);
}

double mean_abs_difference(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += std::abs(a.data()[i] - b.data()[i]);
  return sum / static_cast<double>(a.size());
}

using ::stereocast::testing::distance_to_surface;

Vec3 centre_of(const Shape& shape) {
  return std::visit([](const auto& s) { return s.centre; }, shape);
}

TEST(SynthSequence, FramesChangeLittleAndSmoothly) {
  for (const bool rig_motion : {false, true}) {
    for (const std::string& name : scene_names()) {
      const Sequence sequence = sequence_of(name, rig_motion);
      std::vector<Image> frames;
      for (std::int64_t f = 0; f < 6; ++f) frames.push_back(render_left(sequence, f).colour);
      for (std::size_t f = 1; f < frames.size(); ++f) {
        const double step = mean_abs_difference(frames[f - 1], frames[f]);
        EXPECT_GT(step, 0.05) << name << " frame " << f << ": nothing moves";
        // Detailed textures moving a pixel or two: a few levels (50 frames apart: ~16).
        EXPECT_LT(step, 10.0) << name << " frame " << f << ": a jump, not video";
      }
      // Motion accumulates: five frames apart differ more than neighbours do.
      EXPECT_GT(mean_abs_difference(frames[0], frames[5]),
                1.5 * mean_abs_difference(frames[0], frames[1]))
          << name;
    }
  }
}

TEST(SynthSequence, AFrameDependsOnItsIndexAlone) {
  const Sequence a = sequence_of("occluders", true), b = sequence_of("occluders", true);
  const Rendering late_first = render_left(a, 37);
  render_left(a, 3);
  EXPECT_EQ(render_left(b, 37).colour, late_first.colour);
  EXPECT_EQ(render_left(a, 37).delta, late_first.delta);
}

TEST(SynthSequence, ObjectsMoveLaterallyAndInDepthWhileTheBackgroundStays) {
  for (const std::string& name : scene_names()) {
    const Sequence sequence = sequence_of(name);
    double most_x = 0, most_z = 0;
    for (std::size_t i = 0; i < sequence.scene.surfaces.size(); ++i) {
      const Vec3 rest = centre_of(sequence.scene.surfaces[i].shape);
      for (std::int64_t f = 0; f < 200; f += 5) {
        const Vec3 c = centre_of(scene_at(sequence, f).surfaces[i].shape);
        if (!sequence.motions[i]) {
          ASSERT_EQ(c, rest) << name << " surface " << i;
        }
        most_x = std::max(most_x, std::abs(c.x - rest.x));
        most_z = std::max(most_z, std::abs(c.z - rest.z));
      }
    }
    EXPECT_GT(most_x, 0.3) << name;
    EXPECT_GT(most_z, 0.3) << name;
    EXPECT_FALSE(sequence.motions[0]) << name << ": the background moves";
  }
}

TEST(SynthSequence, DeltaOfEveryFrameIsExactForThatFramesScene) {
  for (const std::string& name : scene_names()) {
    const Sequence sequence = sequence_of(name, true);
    for (const std::int64_t frame : {0, 13, 57}) {
      const Scene scene = scene_at(sequence, frame);
      const std::vector<RigCamera> rig = rig_at(sequence, frame, kWidth, kHeight).value();
      for (const RigCamera& camera : rig) {
        const Rendering r = render(scene, camera.view);
        double worst = 0;
        for (int y = 0; y < kHeight; ++y) {
          for (int x = 0; x < kWidth; ++x) {
            ASSERT_GE(r.surface.at(x, y), 0) << name << ": the background must fill the view";
            const Vec3 X = camera.view.point_at(x, y, r.delta.at(x, y));
            const Shape& shape = scene.surfaces[r.surface.at(x, y)].shape;
            worst = std::max(worst, distance_to_surface(shape, X) / norm(X - camera.view.C()));
          }
        }
        EXPECT_LT(worst, 4e-7) << name << " frame " << frame << " " << camera.name;
      }
    }
  }
}

TEST(SynthSequence, StaticBackgroundHasTheSameDeltaInEveryFrameOfAStaticRig) {
  for (const std::string& name : scene_names()) {
    const Sequence sequence = sequence_of(name);
    const Rendering first = render_left(sequence, 0), later = render_left(sequence, 40);
    int background = 0, changed = 0;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        const int a = first.surface.at(x, y), b = later.surface.at(x, y);
        if (a == b && !sequence.motions[a]) {
          ++background;
          ASSERT_EQ(first.delta.at(x, y), later.delta.at(x, y)) << name << " " << x << "," << y;
          ASSERT_EQ(first.colour.at(x, y, 1), later.colour.at(x, y, 1)) << name;
        }
        changed += first.delta.at(x, y) != later.delta.at(x, y);
      }
    }
    EXPECT_GT(background, kWidth * kHeight / 4) << name;
    EXPECT_GT(changed, kWidth * kHeight / 50) << name << ": the objects stand still";
  }
}

TEST(SynthSequence, MovingSurfacesCarryTheirTextures) {
  // A point of a surface keeps its colour as the surface moves: textures do not swim.
  const Sequence sequence = sequence_of("boxes");
  for (std::size_t i = 0; i < sequence.scene.surfaces.size(); ++i) {
    if (!sequence.motions[i]) continue;
    const Surface& rest = sequence.scene.surfaces[i];
    const RigidTransform t = motion_at(*sequence.motions[i], 77);
    const Surface now = scene_at(sequence, 77).surfaces[i];
    for (const Vec3 offset : {Vec3{0.1, 0.2, -0.1}, Vec3{-0.3, 0.05, 0.2}}) {
      const Vec3 X = centre_of(rest.shape) + offset;
      const Vec3 moved_X = t.rotation * X + t.translation;
      const Colour a = evaluate(rest.texture, X), b = evaluate(now.texture, moved_X);
      EXPECT_NEAR(a.r, b.r, 1e-9) << i;
      EXPECT_NEAR(a.g, b.g, 1e-9) << i;
      EXPECT_NEAR(a.b, b.b, 1e-9) << i;
    }
  }
}

TEST(SynthSequence, RigMotionMovesBothCamerasAsOne) {
  const Sequence still = sequence_of("slanted"), moving = sequence_of("slanted", true);
  const std::vector<RigCamera> rest = rig_at(still, 30, kWidth, kHeight).value();
  EXPECT_EQ(rest[0].view.C(), (Vec3{0, 0, 0}));
  EXPECT_EQ(rest[1].view.C(), (Vec3{still.scene.baseline, 0, 0}));
  EXPECT_EQ(*rest[0].R, Mat3::identity());
  const std::vector<RigCamera> rig = rig_at(moving, 30, kWidth, kHeight).value();
  ASSERT_EQ(rig.size(), 2u);
  EXPECT_EQ(rig[0].name, "left");
  EXPECT_EQ(rig[1].name, "right");
  EXPECT_GT(norm(rig[0].view.C()), 0.05);
  EXPECT_GT(max_abs_difference(*rig[0].R, Mat3::identity()), 1e-3) << "the rig should pan";
  EXPECT_EQ(*rig[0].R, *rig[1].R);
  EXPECT_NEAR(norm(rig[1].view.C() - rig[0].view.C()), moving.scene.baseline, 1e-12);
  // The baseline stays along the cameras' own x axis: the pair stays rectified.
  EXPECT_NEAR(dot(rig[0].R->row(0), rig[1].view.C() - rig[0].view.C()), moving.scene.baseline,
              1e-12);
}

TEST(SynthSequence, UnknownScenesAndMisplacedPhotosAreRefused) {
  const Result<Sequence> unknown = make_sequence("teapot", {});
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().code(), ErrorCode::kInvalidArgument);
  for (const std::string& name : sequence_scene_names())
    EXPECT_NE(unknown.status().message().find(name), std::string::npos) << name;
  EXPECT_FALSE(make_sequence("photo", {}).ok()) << "the photo scene needs photographs";
  SequenceOptions with_photo;
  with_photo.photos.push_back(Image(8, 8, 3, 100));
  EXPECT_FALSE(make_sequence("boxes", with_photo).ok());
  with_photo.photos.push_back(Image(8, 8, 1, 100));
  EXPECT_FALSE(make_sequence("photo", with_photo).ok()) << "a grey photo is not RGB";
}

// ---- The photo scene ---------------------------------------------------------------------

// A magenta and green checkerboard of 4 px squares: colours no procedural texture makes.
Image checkerboard() {
  Image image(32, 24, 3);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const bool magenta = ((x / 4) + (y / 4)) % 2 == 0;
      image.at(x, y, 0) = magenta ? 230 : 20;
      image.at(x, y, 1) = magenta ? 20 : 210;
      image.at(x, y, 2) = magenta ? 230 : 20;
    }
  }
  return image;
}

// Fractions of pixels that are clearly magenta and clearly green.
std::pair<double, double> checker_colours(const Image& image) {
  int magenta = 0, green = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const int r = image.at(x, y, 0), g = image.at(x, y, 1), b = image.at(x, y, 2);
      magenta += r > 3 * g + 30 && b > 3 * g + 30;
      green += g > 3 * r + 30 && g > 3 * b + 30;
    }
  }
  const double n = image.width() * image.height();
  return {magenta / n, green / n};
}

TEST(SynthSequencePhoto, ShowsTheColoursOfTheGivenPhotograph) {
  // Through a file, as the tool reads it.
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "stereocast_synth_checkerboard.png";
  ASSERT_TRUE(write_image(path.string(), checkerboard()).ok());
  SequenceOptions options;
  options.photos.push_back(read_image(path.string()).value());
  options.width = kWidth;
  const Sequence photo = make_sequence("photo", options).value();
  EXPECT_EQ(photo.scene.name, "photo");
  for (const Surface& surface : photo.scene.surfaces) EXPECT_TRUE(surface.photo);

  for (const std::int64_t frame : {0, 20}) {
    const auto [magenta, green] = checker_colours(render_left(photo, frame).colour);
    EXPECT_GT(magenta, 0.25) << frame;
    EXPECT_GT(green, 0.25) << frame;
  }
  const auto [magenta, green] = checker_colours(render_left(sequence_of("boxes"), 0).colour);
  EXPECT_LT(magenta + green, 0.01) << "the procedural scene should not look like the photo";
  std::filesystem::remove(path);
}

TEST(SynthSequencePhoto, OnePhotoPixelSpansAboutOneImagePixel) {
  // The back wall (depth 11) seen head-on: the checkerboard's 4 px squares are ~4 px wide,
  // 8 where a tile meets its mirror image (7 colour changes per 32 px tile).
  SequenceOptions options;
  options.photos.push_back(checkerboard());
  options.width = kWidth;
  const Rendering r = render_left(make_sequence("photo", options).value(), 0);
  int steps = 0, changes = 0;
  for (int y = 0; y < kHeight / 3; ++y) {  // high on the wall, over most objects
    int row_steps = 0, row_changes = 0;
    for (int x = 1; x < kWidth; ++x) {
      if (r.surface.at(x, y) != 0 || r.surface.at(x - 1, y) != 0) continue;
      ++row_steps;
      row_changes += (r.colour.at(x, y, 1) > r.colour.at(x, y, 0)) !=
                     (r.colour.at(x - 1, y, 1) > r.colour.at(x - 1, y, 0));
    }
    if (row_changes == 0) continue;  // a row between two rows of squares, where they blend
    steps += row_steps, changes += row_changes;
  }
  ASSERT_GT(steps, kWidth * kHeight / 6);
  EXPECT_NEAR(double(steps) / changes, 32.0 / 7, 0.4);
}

TEST(SynthSequencePhoto, MovingPhotoSurfacesCarryThePhoto) {
  SequenceOptions options;
  options.photos.push_back(checkerboard());
  const Sequence sequence = make_sequence("photo", options).value();
  for (std::size_t i = 0; i < sequence.scene.surfaces.size(); ++i) {
    if (!sequence.motions[i]) continue;
    const Surface& rest = sequence.scene.surfaces[i];
    const RigidTransform t = motion_at(*sequence.motions[i], 51);
    const Surface now = scene_at(sequence, 51).surfaces[i];
    const Vec3 X = centre_of(rest.shape) + Vec3{0.05, -0.02, 0.03};
    const Vec3 n = normalized(Vec3{0.2, -0.3, -1});
    const Colour a = evaluate(*rest.photo, X, n);
    const Colour b = evaluate(*now.photo, t.rotation * X + t.translation, t.rotation * n);
    EXPECT_NEAR(a.r, b.r, 1e-9) << i;
    EXPECT_NEAR(a.g, b.g, 1e-9) << i;
  }
}

}  // namespace
}  // namespace stereocast::synth
