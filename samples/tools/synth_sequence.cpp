#include "synth_sequence.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "stereocast/image_io.h"
#include "stereocast/limits.h"
#include "stereocast/rig_file.h"
#include "stereocast/synth_sequence.h"
#include "stereocast/synth_sequence_files.h"

namespace stereocast::synth_tool {
namespace {

static_assert(kMaxImageSide == limits::kMaxSide, "--size must accept what the library does");

struct SequenceOptions {
  std::string scene = "boxes";
  std::int64_t frames = 50;
  std::string size = "480x360";
  double fps = 25;
  bool rig_motion = false;
  std::vector<std::string> texture_images;
  std::string truth;
  std::string output;
};

Status run_sequence(const SequenceOptions& options) {
  synth::SequenceFiles files;
  STEREOCAST_RETURN_IF_ERROR(parse_size(options.size, files.width, files.height));
  files.dir = options.output;
  files.frames = options.frames;
  files.fps = options.fps;
  // The library says the same without naming flags.
  const bool photo_scene = options.scene == "photo";
  if (photo_scene && options.texture_images.empty())
    return Status(ErrorCode::kInvalidArgument, "--scene photo needs --texture-image FILE...");
  if (!photo_scene && !options.texture_images.empty())
    return Status(ErrorCode::kInvalidArgument, "--texture-image is for --scene photo only");
  synth::SequenceOptions scene_options;
  scene_options.rig_motion = options.rig_motion;
  scene_options.width = files.width;
  for (const std::string& path : options.texture_images) {
    STEREOCAST_ASSIGN_OR_RETURN(Image photo, read_image(path));
    scene_options.photos.push_back(std::move(photo));
  }
  STEREOCAST_ASSIGN_OR_RETURN(const synth::Sequence sequence,
                              synth::make_sequence(options.scene, scene_options));
  if (!options.truth.empty()) {
    STEREOCAST_ASSIGN_OR_RETURN(files.truth, read_rig_file(options.truth));
  }

  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  STEREOCAST_RETURN_IF_ERROR(synth::write_sequence(sequence, files, [&](std::int64_t frame) {
    // A line per frame tells a long run's progress without flooding a short one's output.
    if (files.frames > 1)
      std::fprintf(stderr, "frame %lld/%lld, %.1f s\n", static_cast<long long>(frame + 1),
                   static_cast<long long>(files.frames), seconds());
  }));
  std::printf("sequence: scene '%s', %lld frames %dx%d at %g fps (%s rig) -> %s, %.1f s\n",
              options.scene.c_str(), static_cast<long long>(files.frames), files.width,
              files.height, files.fps, sequence.rig_motion ? "moving" : "static",
              options.output.c_str(), seconds());
  return Status::Ok();
}

}  // namespace

Subcommand add_sequence_command(CLI::App& app) {
  auto options = std::make_shared<SequenceOptions>();
  CLI::App* command = app.add_subcommand(
      "sequence", "Render a scene in motion: numbered frames, exact δ, rigs and timestamps");
  std::string scenes;
  for (const std::string& name : synth::sequence_scene_names())
    scenes += (scenes.empty() ? "" : ", ") + name;
  command->add_option("--scene", options->scene, "Scene name: " + scenes)->capture_default_str();
  command
      ->add_option("--frames", options->frames,
                   "Number of frames, 1.." + std::to_string(synth::kMaxSequenceFrames))
      ->capture_default_str();
  command->add_option("--size", options->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  command->add_option("--fps", options->fps, "Frame rate, for timestamps.csv")
      ->capture_default_str();
  command->add_flag("--rig-motion", options->rig_motion,
                    "Move the rig too (sideways, in depth, panning); writes DIR/rig_%04d.json");
  command->add_option("--texture-image", options->texture_images,
                      "Photographs for --scene photo, one or more, assigned to surfaces in turn");
  command->add_option("--truth", options->truth,
                      "Camera file (spec/rig.md): also write DIR/truth/<name>_%04d.png");
  command->add_option("-o,--output", options->output, "Output directory (created if needed)")
      ->required();
  command->footer(
      "Objects move smoothly (sideways and in depth, some spinning) as functions of the frame\n"
      "index; the background and, without --rig-motion, the rig stay. Writes, frames from 0:\n"
      "  DIR/left_%04d.png, DIR/right_%04d.png, DIR/left_delta_%04d.exr, DIR/right_delta_%04d.exr\n"
      "  (float, channel 'delta', δ = 1/Z for the rig's cameras), DIR/rig.json (frame 0),\n"
      "  DIR/rig_%04d.json (with --rig-motion), DIR/truth/<name>_%04d.png (with --truth; the\n"
      "  cameras stay where the file puts them) and DIR/timestamps.csv (frame,timestamp_ns).\n"
      "The photo scene is the boxes scene textured with photographs at about one photo pixel\n"
      "per image pixel, for bit rates like real footage's.\n"
      "Examples:\n"
      "  stereocast-synth sequence --scene occluders --frames 50 --size 640x480 -o out/seq\n"
      "  stereocast-synth sequence --scene photo --texture-image cones/im2.png tsukuba.png \\\n"
      "      --frames 10 --size 1920x1080 --rig-motion -o out/photo\n"
      "  stereocast-enc --left out/seq/left_%04d.png --right out/seq/right_%04d.png \\\n"
      "      --rig out/seq/rig.json --delta-left out/seq/left_delta_%04d.exr \\\n"
      "      --delta-right out/seq/right_delta_%04d.exr --timestamps out/seq/timestamps.csv \\\n"
      "      -o out/seq.scast");
  return {command, [options] { return run_sequence(*options); }};
}

}  // namespace stereocast::synth_tool
