// stereocast-synth: renders the synthetic scenes with exact generalized disparity.
//
// Subcommands (each registered by its own add_*_command, run by its own function):
//   pair   the scene's default reference rig: two images, two δ maps and rig.json
//   truth  ground truth (image + δ map) for every camera of a camera file
//   demo   render the pair, then warp it to a head track and write stereo frames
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
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stereocast/camera.h"
#include "stereocast/image_io.h"
#include "stereocast/status.h"
#include "stereocast/synth.h"
#include "synth_demo.h"
#include "tool_steps.h"

#ifndef STEREOCAST_VERSION
#define STEREOCAST_VERSION "unknown"
#endif

namespace {

using stereocast::synth_tool::kMaxImageSide;
using stereocast::synth_tool::make_output_directory;
using stereocast::synth_tool::parse_size;
using stereocast::synth_tool::Subcommand;

using nlohmann::json;
using nlohmann::ordered_json;  // written files keep the schema's key order
using stereocast::ErrorCode;
using stereocast::Mat3;
using stereocast::Result;
using stereocast::Status;
using stereocast::Vec3;
using stereocast::View;
namespace synth = stereocast::synth;

// A camera as a camera file states it. Views built from K, R, C use P = Rᵀ·K⁻¹ exactly.
struct NamedCamera {
  std::string name;
  View view;
};

// ---- Camera files -----------------------------------------------------------------------

ordered_json vec3_json(const Vec3& v) { return ordered_json::array({v.x, v.y, v.z}); }

ordered_json mat3_json(const Mat3& m) {
  return ordered_json::array({vec3_json(m.row(0)), vec3_json(m.row(1)), vec3_json(m.row(2))});
}

ordered_json krc_camera_json(const std::string& name, int width, int height, const Mat3& K,
                             const Mat3& R, const Vec3& C) {
  return {{"name", name},      {"width", width},    {"height", height},
          {"K", mat3_json(K)}, {"R", mat3_json(R)}, {"C", vec3_json(C)}};
}

bool read_vec3(const json& value, Vec3& out) {
  if (!value.is_array() || value.size() != 3) return false;
  for (const json& e : value)
    if (!e.is_number()) return false;
  out = {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
  return true;
}

bool read_mat3(const json& value, Mat3& out) {
  if (!value.is_array() || value.size() != 3) return false;
  Vec3 rows[3];
  for (int r = 0; r < 3; ++r)
    if (!read_vec3(value[r], rows[r])) return false;
  out = Mat3::from_rows(rows[0], rows[1], rows[2]);
  return true;
}

// A name that is safe as the stem of an output file name.
bool is_file_stem(const std::string& name) {
  return !name.empty() && name != "." && name != ".." &&
         name.find_first_of("/\\") == std::string::npos;
}

// The view of one camera entry, from "K", "R", "C" or from "C", "U", "V", "O".
Result<View> parse_view(const json& cam, int width, int height) {
  const Status malformed(ErrorCode::kParseError,
                         R"(needs "C" ([x, y, z]) and either "K", "R" (3x3, row-major) or )"
                         R"("U", "V", "O" ([x, y, z]))");
  Vec3 C;
  if (!cam.contains("C") || !read_vec3(cam["C"], C)) return malformed;
  if (cam.contains("K") || cam.contains("R")) {
    Mat3 K, R;
    if (!cam.contains("K") || !read_mat3(cam["K"], K) || !cam.contains("R") ||
        !read_mat3(cam["R"], R))
      return malformed;
    return View::from_krc(K, R, C, width, height);
  }
  Vec3 U, V, O;
  if (!cam.contains("U") || !read_vec3(cam["U"], U) || !cam.contains("V") ||
      !read_vec3(cam["V"], V) || !cam.contains("O") || !read_vec3(cam["O"], O))
    return malformed;
  return View::from_uvo(C, U, V, O, width, height);
}

// One entry of "cameras"; `where` names it in messages, e.g. "cams.json: cameras[1]".
Result<NamedCamera> parse_camera(const json& cam, const std::string& where) {
  const auto fail = [&](const std::string& what) {
    return Status(ErrorCode::kParseError, where + ": " + what);
  };
  if (!cam.is_object()) return fail("must be an object");
  if (!cam.contains("name") || !cam["name"].is_string() ||
      !is_file_stem(cam["name"].get<std::string>()))
    return fail("\"name\" must be a non-empty string usable as a file name");
  const std::string name = cam["name"].get<std::string>();
  for (const char* key : {"width", "height"}) {
    if (!cam.contains(key) || !cam[key].is_number_integer() || cam[key].get<long long>() <= 0 ||
        cam[key].get<long long>() > kMaxImageSide)
      return fail("\"" + std::string(key) + "\" must be an integer in 1.." +
                  std::to_string(kMaxImageSide));
  }
  const Result<View> view = parse_view(cam, cam["width"].get<int>(), cam["height"].get<int>());
  if (!view.ok())
    return Status(view.status().code(), where + " (\"" + name + "\"): " + view.status().message());
  return NamedCamera{name, *view};
}

Result<json> read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status(ErrorCode::kIoError, path + ": cannot open for reading");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    // e.what() says where: "[json.exception.parse_error.101] parse error at line 3, ...".
    return Status(ErrorCode::kParseError, path + ": not valid JSON: " + e.what());
  }
}

Result<std::vector<NamedCamera>> read_camera_file(const std::string& path) {
  Result<json> document = read_json_file(path);
  if (!document.ok()) return document.status();
  if (!document->is_object() || !document->contains("cameras") ||
      !(*document)["cameras"].is_array() || (*document)["cameras"].empty())
    return Status(ErrorCode::kParseError,
                  path + ": expected {\"cameras\": [...]} with at least one camera");
  std::vector<NamedCamera> cameras;
  for (std::size_t i = 0; i < (*document)["cameras"].size(); ++i) {
    const std::string where = path + ": cameras[" + std::to_string(i) + "]";
    Result<NamedCamera> camera = parse_camera((*document)["cameras"][i], where);
    if (!camera.ok()) return camera.status();
    for (const NamedCamera& earlier : cameras)
      if (earlier.name == camera->name)
        return Status(ErrorCode::kParseError, where + ": duplicate name \"" + earlier.name +
                                                  "\" (output files would collide)");
    cameras.push_back(std::move(*camera));
  }
  return cameras;
}

Status write_json_file(const std::string& path, const ordered_json& document) {
  std::ofstream out(path);
  out << document.dump(2) << '\n';
  out.close();
  if (!out) return Status(ErrorCode::kIoError, path + ": cannot write");
  return Status::Ok();
}

// ---- Shared steps -----------------------------------------------------------------------

// Renders `camera` and writes DIR/<name>.png and DIR/<name>_delta.exr.
Status render_to_files(const synth::Scene& scene, const NamedCamera& camera,
                       const std::string& dir) {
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
Result<std::vector<NamedCamera>> rig_cameras(const synth::Rig& rig, ordered_json& cameras) {
  std::vector<NamedCamera> named;
  const struct {
    const char* name;
    const View& view;
  } sides[] = {{"left", rig.left}, {"right", rig.right}};
  for (const auto& [name, view] : sides) {
    const double w = view.width(), h = view.height();
    const Mat3 K = Mat3::from_rows({w, 0, (w - 1) / 2}, {0, w, (h - 1) / 2}, {0, 0, 1});
    Result<View> rebuilt =
        View::from_krc(K, Mat3::identity(), view.C(), view.width(), view.height());
    if (!rebuilt.ok()) return rebuilt.status();
    if (stereocast::max_abs_difference(rebuilt->P(), view.P()) > 1e-12)
      return Status(ErrorCode::kInvalidArgument,
                    "the default rig is not the centred pinhole pair synth.h states");
    cameras.push_back(
        krc_camera_json(name, view.width(), view.height(), K, Mat3::identity(), view.C()));
    named.push_back({name, *rebuilt});
  }
  return named;
}

Status run_pair(const PairOptions& options) {
  int width = 0, height = 0;
  STEREOCAST_RETURN_IF_ERROR(parse_size(options.size, width, height));
  Result<synth::Scene> scene = synth::make_scene(options.scene);
  if (!scene.ok()) return scene.status();
  ordered_json cameras = ordered_json::array();
  Result<std::vector<NamedCamera>> named =
      rig_cameras(synth::default_rig(*scene, width, height), cameras);
  if (!named.ok()) return named.status();
  STEREOCAST_RETURN_IF_ERROR(make_output_directory(options.output));
  for (const NamedCamera& camera : *named)
    STEREOCAST_RETURN_IF_ERROR(render_to_files(*scene, camera, options.output));
  const std::string rig_path = (std::filesystem::path(options.output) / "rig.json").string();
  STEREOCAST_RETURN_IF_ERROR(write_json_file(rig_path, ordered_json{{"cameras", cameras}}));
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
  Result<synth::Scene> scene = synth::make_scene(options.scene);
  if (!scene.ok()) return scene.status();
  Result<std::vector<NamedCamera>> cameras = read_camera_file(options.cameras);
  if (!cameras.ok()) return cameras.status();
  STEREOCAST_RETURN_IF_ERROR(make_output_directory(options.output));
  for (const NamedCamera& camera : *cameras)
    STEREOCAST_RETURN_IF_ERROR(render_to_files(*scene, camera, options.output));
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
             "\nExamples:\n"
             "  stereocast-synth demo -o out/demo\n"
             "  stereocast-synth pair --scene boxes --size 480x360 -o out/boxes\n"
             "  stereocast-synth truth --scene boxes --cameras out/boxes/rig.json -o out/check");
  const std::vector<Subcommand> subcommands = {add_pair_command(app), add_truth_command(app),
                                               stereocast::synth_tool::add_demo_command(app)};
  CLI11_PARSE(app, argc, argv);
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
