#include "synth_demo.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "stereocast/decoder.h"
#include "stereocast/display.h"
#include "stereocast/image_io.h"
#include "stereocast/image_metrics.h"
#include "stereocast/synth.h"

namespace stereocast::synth_tool {
namespace {

struct DemoOptions {
  std::string scene = "boxes";
  std::string size = "480x360";
  int frames = 24;
  double sway_m = 0.12;
  bool truth = false;
  std::string output;
};

// A 24-inch 16:9 desktop monitor, shown at a preview resolution, viewed from 0.6 m.
Result<Display> desktop_display() { return centred_display(0.531, 0.299, 640, 360, 0.6); }

std::string frame_path(const std::string& dir, int frame, const char* suffix) {
  char name[64];
  std::snprintf(name, sizeof name, "%06d_%s.png", frame, suffix);
  return (std::filesystem::path(dir) / name).string();
}

// The pair as a receiver gets it: one access unit in a lossless stream, made current in a
// Decoder (two threads: the eyes render side by side).
Result<Decoder> receiver_for(const synth::Scene& scene, const synth::Rig& rig) {
  AccessUnit unit;
  for (const auto& [view, name] : {std::pair{rig.left, "left"}, std::pair{rig.right, "right"}}) {
    synth::Rendering r = synth::render(scene, view);
    unit.views.push_back({name, view, std::move(r.colour), std::move(r.delta), {}});
  }
  StreamWriter writer{StreamOptions{}};
  STEREOCAST_RETURN_IF_ERROR(writer.add(unit));
  DecoderOptions options;
  options.threads = 2;
  return Decoder::of_whole_stream(writer.finish(), options);
}

Status run_demo(const DemoOptions& options) {
  int width = 0, height = 0;
  STEREOCAST_RETURN_IF_ERROR(parse_size(options.size, width, height));
  if (options.frames < 1) return Status(ErrorCode::kInvalidArgument, "--frames must be at least 1");
  STEREOCAST_ASSIGN_OR_RETURN(const synth::Scene scene, synth::make_scene(options.scene));
  const synth::Rig rig = synth::default_rig(scene, width, height);
  STEREOCAST_ASSIGN_OR_RETURN(Decoder decoder, receiver_for(scene, rig));
  const Reference& left = decoder.unit().references[0];
  const Reference& right = decoder.unit().references[1];
  STEREOCAST_ASSIGN_OR_RETURN(const Display display, desktop_display());
  const Vec3 centres[] = {rig.left.C(), rig.right.C()};
  STEREOCAST_ASSIGN_OR_RETURN(const Placement placement,
                              default_placement(display, rig.left, left.delta(), centres));

  STEREOCAST_RETURN_IF_ERROR(make_output_directory(options.output));
  const std::string dir = options.output;
  STEREOCAST_RETURN_IF_ERROR(write_image(dir + "/reference_left.png", left.colour()));
  STEREOCAST_RETURN_IF_ERROR(write_image(dir + "/reference_right.png", right.colour()));

  double hole_sum = 0, psnr_sum = 0, seconds = 0;
  for (int frame = 0; frame < options.frames; ++frame) {
    const double phase = 2 * std::numbers::pi * frame / options.frames;
    Pose head;
    head.p = display.nominal_eye() + display.screen().right * (options.sway_m * std::sin(phase));
    const EyePair eyes = eyes_for_pose(display, head);
    std::vector<View> desired;
    for (const Vec3& eye : {eyes.left, eyes.right}) {
      STEREOCAST_ASSIGN_OR_RETURN(const View eye_view, display.eye_view(eye));
      desired.push_back(placement.view_to_scene(eye_view));
    }
    WarpedImage eye_images[2];
    const auto start = std::chrono::steady_clock::now();
    decoder.render(desired, eye_images);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (int e = 0; e < 2; ++e) {
      const char* suffix = e == 0 ? "left" : "right";
      hole_sum += eye_images[e].hole_fraction();
      STEREOCAST_RETURN_IF_ERROR(write_image(frame_path(dir, frame, suffix), eye_images[e].colour));
      if (options.truth) {
        const synth::Rendering truth = synth::render(scene, desired[e]);
        psnr_sum += psnr(eye_images[e].colour, truth.colour);
        STEREOCAST_RETURN_IF_ERROR(write_image(
            frame_path(dir, frame, (std::string(suffix) + "_truth").c_str()), truth.colour));
      }
    }
  }
  const int eyes_written = 2 * options.frames;
  std::printf("demo: scene '%s', references %dx%d, baseline %.0f mm on the display (IPD %.0f mm)\n",
              options.scene.c_str(), width, height,
              1000 * placement.scale * norm(rig.right.C() - rig.left.C()),
              1000 * display.viewer().ipd_m);
  std::printf("demo: %d stereo frames %dx%d per eye -> %s/NNNNNN_{left,right}.png\n",
              options.frames, display.screen().width_px, display.screen().height_px, dir.c_str());
  std::printf(
      "demo: %.2f%% of each eye synthesised by hole filling; %.1f ms per stereo frame (two "
      "threads)\n",
      100 * hole_sum / eyes_written, 1000 * seconds / options.frames);
  if (options.truth)
    std::printf("demo: PSNR against the rendered ground truth %.2f dB (mean over eyes)\n",
                psnr_sum / eyes_written);
  return Status::Ok();
}

}  // namespace

Subcommand add_demo_command(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  CLI::App* command = app.add_subcommand(
      "demo", "Render a reference pair, warp it to a swaying head, write stereo frames");
  command->add_option("--scene", options->scene, "Scene name")
      ->check(CLI::IsMember(synth::scene_names()))
      ->capture_default_str();
  command->add_option("--size", options->size, "Reference image size WIDTHxHEIGHT")
      ->capture_default_str();
  command->add_option("--frames", options->frames, "Frames in one sway cycle")
      ->capture_default_str();
  command->add_option("--sway", options->sway_m, "Sideways head amplitude, metres")
      ->capture_default_str();
  command->add_flag("--truth", options->truth,
                    "Also render each eye's ground truth (NNNNNN_left_truth.png) and report PSNR");
  command->add_option("-o,--output", options->output, "Output directory (created if needed)")
      ->required();
  command->footer(
      "The head sways across a 24\" desktop monitor at 0.6 m; the scene is placed with zero\n"
      "parallax at its median depth. Writes DIR/reference_{left,right}.png and\n"
      "DIR/NNNNNN_left.png, DIR/NNNNNN_right.png per frame.\n"
      "Example: stereocast-synth demo --scene occluders --frames 48 --truth -o out/demo");
  return {command, [options] { return run_demo(*options); }};
}

}  // namespace stereocast::synth_tool
