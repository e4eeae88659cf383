// stereocast-dec: the receiver. Reads a stream and synthesises what each camera of a camera
// file, each eye of a tracked viewer or of a head-mounted display, or each view of a
// light-field display (a quilt) should see.
//
// Exit codes (scripts may rely on them):
//   0 success; 1 usage error (also a --quilt or --view-cone that is not valid, or a quilt
//   beyond the size limits); 2 unreadable input (stream, camera, display or track file);
//   3 damaged stream (the intact units were decoded and rendered, the damage reported);
//   4 some poses or cameras could not be rendered (an eye on or behind the screen, a view
//     that sees nothing of the scene; the others were);
//   5 output failure (a file could not be written).
// A URL (udp://, rtp://, srt://) is received live: joined wherever the programme is, waiting
// for the sender up to --wait seconds (exit 2 after), ending when nothing comes for --idle.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "finite_option.h"
#include "live_receive.h"
#include "render_jobs.h"
#include "stereocast/decoder.h"
#include "stereocast/input_file.h"
#include "stereocast/process_memory.h"

#ifndef STEREOCAST_VERSION
#define STEREOCAST_VERSION "unknown"
#endif

namespace stereocast::dec {
namespace {

enum ExitCode {
  kSuccess = 0,
  kUsage = 1,
  kUnreadable = 2,
  kDamaged = 3,
  kBadPose = 4,
  kOutput = 5
};

struct Options : tools::InputOptions {
  std::string output_dir, cameras, display, track, delta_dir, holes_dir, quilt;
  std::string live_report;
  double view_cone = 40;
  std::string layout = "separate", reconstruction = "facets";
  std::string colour;  // empty: the configuration's own (bicubic, or forward with --real-time)
  int threads = 1;
  double fps = 30;
  double predict_ms = 0;
  bool no_exposure = false, verbose = false, real_time = false;
  std::string zone_easing = "off";
};

int fail(ExitCode code, const Status& status) {
  std::cerr << "stereocast-dec: " << status.to_string() << '\n';
  return code;
}

Status make_directory(const std::string& dir) {
  if (dir.empty()) return Status::Ok();
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error)
    return Status(ErrorCode::kIoError, "cannot create directory '" + dir + "': " + error.message());
  return Status::Ok();
}

DecoderOptions decoder_options(const Options& o) {
  DecoderOptions d;
  d.threads = o.threads;
  d.compensate_exposure = !o.no_exposure;
  // A live programme is joined wherever it is: the next random-access unit is the first shown.
  if (is_url(o.input)) d.start = StartMode::kMidStream;
  // Both names were checked when parsed (CLI::IsMember).
  d.synthesis.warp.reconstruction = parse_reconstruction(o.reconstruction).value();
  if (o.real_time) d.synthesis = real_time_synthesis();
  if (!o.colour.empty()) d.synthesis.fetch = parse_colour_fetch(o.colour).value();
  d.zone_easing = o.zone_easing == "on";
  return d;
}

Result<RenderSettings> settings_from(const Options& o) {
  RenderSettings s;
  s.input = o.input;
  s.output_dir = o.output_dir;
  s.delta_dir = o.delta_dir;
  s.holes_dir = o.holes_dir;
  s.predict_s = o.predict_ms / 1000;
  s.verbose = o.verbose;
  s.layout = *parse_stereo_layout(o.layout);
  for (const std::string* dir : {&s.output_dir, &s.delta_dir, &s.holes_dir})
    STEREOCAST_RETURN_IF_ERROR(make_directory(*dir));
  // Hole masks are PNGs named like the colour images: in the same folder they would replace
  // them.
  std::error_code error;
  if (!s.holes_dir.empty() && std::filesystem::equivalent(s.holes_dir, s.output_dir, error))
    return Status(ErrorCode::kInvalidArgument,
                  "--holes " + s.holes_dir +
                      " is the output folder: the masks would replace the colour images; give "
                      "another folder");
  return s;
}

int report(const RenderSummary& summary, const std::string& what, bool verbose) {
  std::cout << "stereocast-dec: " << summary.images << " " << what << ", "
            << (summary.frames ? 1000 * summary.synthesis_seconds / double(summary.frames) : 0.0)
            << " ms of synthesis per frame, " << 100 * summary.hole_fraction
            << "% synthesised by hole filling";
  if (summary.skipped) std::cout << ", " << summary.skipped << " skipped";
  std::cout << '\n';
  if (verbose)
    std::cerr << "stereocast-dec: " << summary.frames << " frames, synthesis "
              << 1000 * summary.synthesis_seconds << " ms in all (worst frame "
              << 1000 * summary.worst_frame_seconds << " ms), " << summary.wall_seconds
              << " s wall time with decoding and writing\n";
  if (!summary.first_error.ok())
    return summary.first_error.code() == ErrorCode::kIoError ? kOutput : kBadPose;
  return summary.damaged ? kDamaged : kSuccess;
}

// A track file in any of its formats (spec/track.md): an HMD track (a line per eye), or one
// of read_head_track's.
struct Tracks {
  HeadTrack head;
  std::optional<HmdTrack> hmd;
};

Result<Tracks> read_tracks(const std::string& path, const Display& display, double fps) {
  STEREOCAST_ASSIGN_OR_RETURN(const std::string text,
                              read_text_file(path, "head track", kMaxTextFileBytes));
  Tracks tracks;
  if (is_hmd_track(text)) {
    STEREOCAST_ASSIGN_OR_RETURN(tracks.hmd, parse_hmd_track(text, path));
    return tracks;
  }
  TrackReadOptions options;
  options.trace_origin = display.nominal_eye();
  options.frame_rate = fps;
  STEREOCAST_ASSIGN_OR_RETURN(tracks.head, parse_head_track(text, path, options));
  return tracks;
}

int run(const Options& o) {
  if (o.cameras.empty() == o.display.empty())
    return fail(kUsage, Status(ErrorCode::kInvalidArgument,
                               "give either --cameras or --display with --track or --quilt"));
  if (!o.display.empty() && o.track.empty() == o.quilt.empty())
    return fail(kUsage,
                Status(ErrorCode::kInvalidArgument, "--display needs either --track or --quilt"));
  std::optional<QuiltLayout> quilt;
  if (!o.quilt.empty()) {
    Result<QuiltLayout> layout = parse_quilt_layout(o.quilt, o.view_cone);
    if (!layout.ok()) return fail(kUsage, layout.status());
    quilt = *layout;
  }
  Result<StreamFile> file = tools::open_input(o, "stereocast-dec");
  if (!file.ok()) return fail(kUnreadable, file.status());
  tools::LiveReport live(o.input, file->transport());
  // The other inputs are read before the stream, so that a mistake in them costs no decoding.
  std::vector<RigCamera> cameras;
  std::optional<DisplaySetup> display;
  Tracks tracks;
  if (!o.cameras.empty()) {
    Result<std::vector<RigCamera>> read = read_rig_file(o.cameras);
    if (!read.ok()) return fail(kUnreadable, read.status());
    cameras = std::move(read).value();
  } else {
    Result<DisplaySetup> read = read_display_file(o.display);
    if (!read.ok()) return fail(kUnreadable, read.status());
    display = std::move(read).value();
    if (quilt) {
      if (const Status fits = check_quilt_size(display->display, *quilt); !fits.ok())
        return fail(kUsage, Status(fits.code(), o.display + ": " + fits.message()));
    } else {
      Result<Tracks> read_track = read_tracks(o.track, display->display, o.fps);
      if (!read_track.ok()) return fail(kUnreadable, read_track.status());
      tracks = std::move(read_track).value();
    }
  }
  Result<RenderSettings> settings = settings_from(o);
  if (!settings.ok())
    return fail(settings.status().code() == ErrorCode::kInvalidArgument ? kUsage : kOutput,
                settings.status());
  settings->on_unit = [&live](const Decoder& d) { live.shown(d); };

  Decoder decoder(decoder_options(o));
  decoder.read_from(std::move(file).value());
  const Result<bool> first = decoder.next_unit();
  const bool damaged = report_stream_errors(decoder, o.input);
  if (!first.ok()) return fail(kUnreadable, first.status());
  if (!*first) {
    live.print_summary("stereocast-dec");
    return fail(kUnreadable,
                Status(ErrorCode::kCorruptStream, o.input + ": no access unit could be decoded"));
  }
  if (o.verbose)
    std::cerr << "stereocast-dec: first access unit, " << decoder.unit().references.size()
              << " reference views\n";
  RenderSummary summary;
  if (display) {
    decoder.set_display(*display);
    if (Result<Placement> placed = decoder.placement(); !placed.ok())
      return fail(kUnreadable, placed.status());
    summary = quilt        ? render_quilts(decoder, display->display, *quilt, *settings)
              : tracks.hmd ? render_hmd_track(decoder, *tracks.hmd, display->display, *settings)
                           : render_track(decoder, tracks.head, *settings);
  } else {
    summary = render_cameras(decoder, cameras, *settings);
  }
  summary.damaged = summary.damaged || damaged || live.damaged();
  live.print_summary("stereocast-dec");
  if (!o.live_report.empty())
    if (const Status written = live.write_json(o.live_report); !written.ok())
      return fail(kOutput, written);
  return report(summary, quilt ? "quilts" : display ? "eye images" : "camera images", o.verbose);
}

}  // namespace
}  // namespace stereocast::dec

int main(int argc, char** argv) {
  stereocast::keep_freed_memory();  // frame after frame: process_memory.h
  using namespace stereocast::dec;
  Options o;
  CLI::App app{"stereocast-dec: synthesise each camera's or each tracked eye's view from a stream"};
  app.set_version_flag("--version", std::string("stereocast-dec ") + STEREOCAST_VERSION);
  stereocast::tools::add_input_options(app, o);
  app.add_option("--live-report", o.live_report,
                 "Write JSON: when the receiver joined, the units shown and lost, the latency "
                 "from the sender's output to each picture");
  app.add_option("-o,--output", o.output_dir, "Output directory (created if needed)")->required();
  app.add_option("--cameras", o.cameras, "Camera file (rig schema): render each camera");
  app.add_option("--display", o.display, "Display file (JSON): render tracked eyes");
  CLI::Option* track =
      app.add_option("--track", o.track,
                     "Head track: t + 4x4, t + position + quaternion, MPEG pose trace, or an HMD "
                     "track (a line per eye: t, eye, position, quaternion, field of view)");
  CLI::Option* quilt =
      app.add_option("--quilt", o.quilt,
                     "COLSxROWS: one quilt per unit for a light-field display (spec/quilt.md), "
                     "view 0 bottom-left; each tile at the display's resolution")
          ->excludes(track);
  app.add_option("--view-cone", o.view_cone,
                 "Degrees the quilt's views span horizontally about the nominal eye")
      ->needs(quilt)
      ->capture_default_str();
  app.add_option("--layout", o.layout, "Stereo output layout")
      ->check(CLI::IsMember({"separate", "top-bottom", "side-by-side", "anaglyph"}))
      ->capture_default_str();
  CLI::Option* reconstruction =
      app.add_option("--reconstruction", o.reconstruction, "Warp reconstruction")
          ->check(CLI::IsMember({"facets", "splats", "points"}))
          ->capture_default_str();
  app.add_option("--colour", o.colour,
                 "bicubic (the default): read colour back from the references; bilinear: "
                 "the same with bilinear interpolation (within 0.06 dB, a quarter of the "
                 "taps); forward: the forward warp's own colours. With --real-time (whose "
                 "own is forward), bilinear reads back from every reference")
      ->check(CLI::IsMember({"bicubic", "bilinear", "forward"}));
  app.add_flag("--real-time", o.real_time,
               "The real-time configuration: splats, forward colours, the other references only "
               "filling what the nearest cannot see (with point samples)")
      ->excludes(reconstruction);
  app.add_option("--fps", o.fps, "Rows per second of an MPEG pose trace")
      ->check(stereocast::tools::finite_in(1e-3, 1e6))
      ->capture_default_str();
  app.add_option("--predict-ms", o.predict_ms,
                 "Predict each head pose this far ahead (the tracker-to-display latency), constant "
                 "velocity")
      ->check(stereocast::tools::finite_in(0, 1000))
      ->capture_default_str();
  app.add_option("--delta", o.delta_dir, "Also write each output's δ' (float EXR) here");
  app.add_option("--holes", o.holes_dir, "Also write each output's hole mask (PNG) here");
  app.add_option("--threads", o.threads, "Worker threads (output identical for any N)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_flag("--no-exposure", o.no_exposure, "Do not compensate exposure between references");
  app.add_option("--zone-easing", o.zone_easing,
                 "on: a head past the stream's declared viewing zone has its eyes eased back "
                 "toward it (spec/display.md); off measures what the references give")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_flag("-v,--verbose", o.verbose, "Progress and details on standard error");
  app.footer(
      "Examples:\n"
      "  stereocast-dec cones.scast --cameras im4.json -o out/            # out/<name>.png\n"
      "  stereocast-dec scene.scast --display samples/displays/desktop.json \\\n"
      "      --track samples/tracks/sway.csv --layout anaglyph -o out/frames   # out/NNNNNN.png\n"
      "  stereocast-dec scene.scast --display lkg.json --quilt 5x9 --view-cone 40 -o out/q\n"
      "      # out/NNNNNN_qs5x9a<aspect>.png, one quilt per unit\n"
      "  stereocast-dec udp://127.0.0.1:5000 --cameras rig.json -o out/live   # a live programme\n"
      "Exit codes: 0 ok, 1 usage, 2 unreadable input, 3 damaged stream (intact parts decoded),\n"
      "4 some poses not renderable (eye on or behind the screen), 5 output failure.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 1, as documented.
    return app.exit(e) == 0 ? 0 : 1;
  }
  return run(o);
}
