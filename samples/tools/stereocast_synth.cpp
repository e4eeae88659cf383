// stereocast-synth: renders the synthetic scenes with exact generalized disparity.
//
// Subcommands (each registered by its own add_*_command, run by its own function):
//   pair   the scene's default reference rig: two images, two δ maps and rig.json
//   truth  ground truth (image + δ map) for every camera of a camera file
//   demo   render the pair, then warp it to a head track and write stereo frames
//   sequence  the scene in motion: numbered frames with exact δ, rigs and timestamps
//
// Camera files: {"cameras": [CAM, ...]} with CAM either
//   {"name", "width", "height", "K": 3x3, "R": 3x3, "C": [x, y, z]}  (P = Rᵀ·K⁻¹, δ = 1/Z)
// or {"name", "width", "height", "C", "U", "V", "O"}                 (P = [U | V | O])
// Matrices are row-major nested arrays. δ maps always belong to the P of their camera.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "stereocast/camera.h"
#include "stereocast/image_io.h"
#include "stereocast/rig_file.h"
#include "stereocast/status.h"
#include "stereocast/synth.h"
#include "synth_demo.h"
#include "synth_sequence.h"
#include "tool_steps.h"

#ifndef STEREOCAST_VERSION
#define STEREOCAST_VERSION "unknown"
#endif

namespace {

using stereocast::synth_tool::kMaxImageSide;
using stereocast::synth_tool::make_output_directory;
using stereocast::synth_tool::parse_size;
using stereocast::synth_tool::Subcommand;

using stereocast::ErrorCode;
using stereocast::Mat3;
using stereocast::Result;
using stereocast::RigCamera;
using stereocast::Status;
using stereocast::Vec3;
using stereocast::View;
namespace synth = stereocast::synth;

// Renders `camera` and writes DIR/<name>.png and DIR/<name>_delta.exr.
Status render_to_files(const synth::Scene& scene, const RigCamera& camera, const std::string& dir) {
  const synth::Rendering rendering = synth::render(scene, camera.view);
  const std::string stem = (std::filesystem::path(dir) / camera.name).string();
  STEREOCAST_RETURN_IF_ERROR(stereocast::write_image(stem + ".png", rendering.colour));
  STEREOCAST_RETURN_IF_ERROR(stereocast::write_delta(stem + "_delta.exr", rendering.delta));
  std::cout << camera.name << ": " << camera.view.width() << "x" << camera.view.height() << " -> "
            << stem << ".png, " << stem << "_delta.exr\n";
  return Status::Ok();
}

// ---- Subcommands ------------------------------------------------------------------------

struct PairOptions {
  std::string scene = "boxes";
  std::string size = "480x360";
  std::string output;
};

// The rig as K, R, C. synth.h states the rig's cameras: focal = width, principal point at
// the image centre, R = I; the views are rebuilt from these numbers (and checked against
// the rig) so that the δ maps written belong exactly to the cameras in rig.json.
Result<std::vector<RigCamera>> rig_cameras(const synth::Rig& rig) {
  std::vector<RigCamera> named;
  const struct {
    const char* name;
    const View& view;
  } sides[] = {{"left", rig.left}, {"right", rig.right}};
  for (const auto& [name, view] : sides) {
    const double w = view.width(), h = view.height();
    const Mat3 K = Mat3::from_rows({w, 0, (w - 1) / 2}, {0, w, (h - 1) / 2}, {0, 0, 1});
    STEREOCAST_ASSIGN_OR_RETURN(
        View rebuilt, View::from_krc(K, Mat3::identity(), view.C(), view.width(), view.height()));
    if (stereocast::max_abs_difference(rebuilt.P(), view.P()) > 1e-12)
      return Status(ErrorCode::kInvalidArgument,
                    "the default rig is not the centred pinhole pair synth.h states");
    named.push_back({name, rebuilt, K, Mat3::identity()});
  }
  return named;
}

Status run_pair(const PairOptions& options) {
  int width = 0, height = 0;
  STEREOCAST_RETURN_IF_ERROR(parse_size(options.size, width, height));
  STEREOCAST_ASSIGN_OR_RETURN(synth::Scene scene, synth::make_scene(options.scene));
  STEREOCAST_ASSIGN_OR_RETURN(std::vector<RigCamera> named,
                              rig_cameras(synth::default_rig(scene, width, height)));
  STEREOCAST_RETURN_IF_ERROR(make_output_directory(options.output));
  for (const RigCamera& camera : named)
    STEREOCAST_RETURN_IF_ERROR(render_to_files(scene, camera, options.output));
  const std::string rig_path = (std::filesystem::path(options.output) / "rig.json").string();
  STEREOCAST_RETURN_IF_ERROR(stereocast::write_rig_file(rig_path, named));
  std::cout << "rig -> " << rig_path << '\n';
  return Status::Ok();
}

Subcommand add_pair_command(CLI::App& app) {
  auto options = std::make_shared<PairOptions>();
  CLI::App* command = app.add_subcommand(
      "pair", "Render a scene's default reference rig: left/right images, δ maps, rig.json");
  command->add_option("--scene", options->scene, "Scene name")
      ->check(CLI::IsMember(synth::scene_names()))
      ->capture_default_str();
  command->add_option("--size", options->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  command->add_option("-o,--output", options->output, "Output directory (created if needed)")
      ->required();
  command->footer(
      "Writes DIR/left.png, DIR/right.png, DIR/left_delta.exr, DIR/right_delta.exr (float,\n"
      "channel 'delta', δ = 1/Z for the cameras' P = Rᵀ·K⁻¹) and DIR/rig.json.\n"
      "Example: stereocast-synth pair --scene occluders --size 640x480 -o out/occluders");
  return {command, [options] { return run_pair(*options); }};
}

struct TruthOptions {
  std::string scene = "boxes";
  std::string cameras;
  std::string output;
};

Status run_truth(const TruthOptions& options) {
  STEREOCAST_ASSIGN_OR_RETURN(synth::Scene scene, synth::make_scene(options.scene));
  STEREOCAST_ASSIGN_OR_RETURN(std::vector<RigCamera> cameras,
                              stereocast::read_rig_file(options.cameras));
  STEREOCAST_RETURN_IF_ERROR(make_output_directory(options.output));
  for (const RigCamera& camera : cameras)
    STEREOCAST_RETURN_IF_ERROR(render_to_files(scene, camera, options.output));
  return Status::Ok();
}

Subcommand add_truth_command(CLI::App& app) {
  auto options = std::make_shared<TruthOptions>();
  CLI::App* command = app.add_subcommand(
      "truth", "Render ground truth (image + exact δ) for every camera of a camera file");
  command->add_option("--scene", options->scene, "Scene name")
      ->check(CLI::IsMember(synth::scene_names()))
      ->capture_default_str();
  command->add_option("--cameras", options->cameras, "Camera file (JSON, see below)")->required();
  command->add_option("-o,--output", options->output, "Output directory (created if needed)")
      ->required();
  command->footer(
      "Writes DIR/<name>.png and DIR/<name>_delta.exr per camera. Camera file:\n"
      "  {\"cameras\": [{\"name\": \"eye\", \"width\": 480, \"height\": 360,\n"
      "                \"K\": [[480,0,239.5],[0,480,179.5],[0,0,1]],\n"
      "                \"R\": [[1,0,0],[0,1,0],[0,0,1]], \"C\": [0.2, 0, 0]}]}\n"
      "  (or \"C\", \"U\", \"V\", \"O\" instead of \"K\", \"R\": P = [U|V|O]).\n"
      "Example: stereocast-synth truth --scene boxes --cameras out/boxes/rig.json -o truth");
  return {command, [options] { return run_truth(*options); }};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stereocast-synth: synthetic scenes with exact generalized disparity (δ)"};
  app.set_version_flag("--version", std::string("stereocast-synth ") + STEREOCAST_VERSION);
  app.require_subcommand(1);
  std::string scenes;
  for (const std::string& name : synth::scene_names()) scenes += " " + name;
  app.footer("Scenes:" + scenes +
             " (and photo, for sequence)\nExamples:\n"
             "  stereocast-synth demo -o out/demo\n"
             "  stereocast-synth pair --scene boxes --size 480x360 -o out/boxes\n"
             "  stereocast-synth truth --scene boxes --cameras out/boxes/rig.json -o out/check\n"
             "  stereocast-synth sequence --scene occluders --frames 50 -o out/seq");
  const std::vector<Subcommand> subcommands = {add_pair_command(app), add_truth_command(app),
                                               stereocast::synth_tool::add_demo_command(app),
                                               stereocast::synth_tool::add_sequence_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 1, as documented.
    return app.exit(e) == 0 ? 0 : 1;
  }
  for (const Subcommand& subcommand : subcommands) {
    if (!subcommand.command->parsed()) continue;
    const Status status = subcommand.run();
    if (!status.ok()) {
      std::cerr << "stereocast-synth " << subcommand.command->get_name() << ": "
                << status.to_string() << '\n';
      return 1;
    }
    return 0;
  }
  return 1;
}
