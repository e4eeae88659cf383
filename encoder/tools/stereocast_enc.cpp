// stereocast-enc: a stereo pair (or a single view with its δ) to a .scast stream.
//
// Exit codes (stable; scripts may rely on them):
//   0  success
//   1  usage error (bad or missing options, a bad file pattern, an output that would
//      overwrite an input)
//   2  unreadable input (a file that is missing, a directory, or not an image/map/rig we read;
//      an image beyond the size limits)
//   3  inconsistent input (sizes that differ, a rig that does not fit the images, a pair
//      that cannot be rectified or is too small to match, a lone view without δ)
//   4  too few matches (a textureless pair, or two images of different scenes)
//   5  output failure (the stream or a --dump-* file cannot be written)
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "enc_inputs.h"
#include "finite_option.h"
#include "stereocast/encoder.h"
#include "stereocast/image_io.h"
#ifdef STEREOCAST_HAVE_BITSTREAM
#include "stereocast/bitstream.h"
#endif

namespace {

using namespace stereocast;
using namespace stereocast::enc_tool;
using stereocast::tools::finite_in;

enum ExitCode {
  kOk = 0,
  kUsage = 1,
  kUnreadable = 2,
  kInconsistent = 3,
  kTooFewMatches = 4,
  kOutputFailure = 5
};

constexpr const char* kExitCodeTable =
    "Exit codes: 0 success, 1 usage error, 2 unreadable input, 3 inconsistent input, "
    "4 too few matches, 5 output failure.";

struct ToolOptions {
  InputSpec input;
  std::string output, dump_delta, dump_matches, texture = "lossless", features = "sift";
  double fps = 25;
  double delta_precision_px = 0.05;
  int threads = 0;
};

int report(int code, const Status& status) {
  std::fprintf(stderr, "stereocast-enc: %s\n", status.to_string().c_str());
  return code;
}

// The exit code a failure's kind gives (the table above).
int exit_code_of(const Status& status) {
  switch (status.code()) {
    case ErrorCode::kIoError:
    case ErrorCode::kUnsupportedFormat:
    case ErrorCode::kParseError:
    case ErrorCode::kLimitExceeded:
      return kUnreadable;
    case ErrorCode::kTooFewMatches:
      return kTooFewMatches;
    default:
      return kInconsistent;
  }
}

void add_known_map_options(CLI::App& app, const char* side, KnownMapSource& source) {
  using Kind = KnownMapSource::Kind;
  const std::string s = side;
  auto* disparity = app.add_option_function<std::string>(
      "--disparity-" + s,
      [&source](const std::string& p) {
        source = {Kind::kDisparity, p};
      },
      "classic disparity (px) of the " + s + " view for the pair (EXR, PFM, PNG, PGM)");
  auto* depth = app.add_option_function<std::string>(
      "--depth-" + s,
      [&source](const std::string& p) {
        source = {Kind::kDepth, p};
      },
      "depth along the optical axis of the " + s + " view");
  auto* delta = app.add_option_function<std::string>(
      "--delta-" + s,
      [&source](const std::string& p) {
        source = {Kind::kDelta, p};
      },
      "generalized disparity of the " + s + " view, relative to its rig camera's P");
  disparity->excludes(depth)->excludes(delta);
  depth->excludes(delta);
}

}  // namespace

namespace {

struct TextureChoice {
  bool jpeg = false;
  int quality = 90;
};

bool parse_texture(const std::string& text, TextureChoice& choice) {
  if (text == "lossless") return choice = {}, true;
  if (text.rfind("jpeg:", 0) != 0) return false;
  try {
    std::size_t used = 0;
    const int quality = std::stoi(text.substr(5), &used);
    if (used != text.size() - 5 || quality < 1 || quality > 100) return false;
    choice = {true, quality};
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

bool parse_features(const std::string& text, FeatureKind& kind) {
  if (text == "sift")
    kind = FeatureKind::kSift;
  else if (text == "orb")
    kind = FeatureKind::kOrb;
  else if (text == "akaze")
    kind = FeatureKind::kAkaze;
  else
    return false;
  return true;
}

struct RunTotals {
  StageTimes times;
  double coding = 0;
  std::size_t bytes = 0;
  int units = 0;
};

void add_times(StageTimes& total, const StageTimes& t) {
  total.features += t.features;
  total.matching += t.matching;
  total.densification += t.densification;
  total.conversion += t.conversion;
}

void report_slow_stages(int frame, const StageTimes& t) {
  const std::pair<const char*, double> stages[] = {{"features", t.features},
                                                   {"matching", t.matching},
                                                   {"densification", t.densification},
                                                   {"conversion", t.conversion}};
  for (const auto& [name, seconds] : stages)
    if (seconds >= 1.0) std::fprintf(stderr, "frame %d: %s %.2f s\n", frame, name, seconds);
}

int write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) return report(kOutputFailure, Status(ErrorCode::kIoError, "cannot write " + path));
  return kOk;
}

// True when `output` is an existing file that is also `input` (through any path or link).
bool same_file(const std::string& output, const std::string& input) {
  std::error_code error;
  return !input.empty() && std::filesystem::exists(output, error) &&
         std::filesystem::equivalent(output, input, error);
}

// Every file the run reads: no output may replace one of them.
std::vector<std::string> input_files(const ToolOptions& o, const FrameSources& sources) {
  std::vector<std::string> files = sources.left_frames;
  for (std::size_t i = 0; i < sources.left_frames.size(); ++i) {
    const std::int64_t n = sources.first_number + std::int64_t(i);
    for (const auto* p : {&sources.right, &sources.known_left, &sources.known_right})
      if (*p) files.push_back((*p)->path(n));
  }
  if (!o.input.rig.empty()) files.push_back(o.input.rig);
  return files;
}

Status check_not_an_input(const std::string& output, const char* what,
                          const std::vector<std::string>& inputs) {
  if (output.empty() || output == "-") return Status::Ok();
  for (const std::string& input : inputs)
    if (same_file(output, input))
      return Status(ErrorCode::kInvalidArgument, std::string(what) + " " + output +
                                                     " is the input " + input +
                                                     ": it would be overwritten");
  return Status::Ok();
}

#ifdef STEREOCAST_HAVE_BITSTREAM
// A δ plane whose range needs more than 65536 steps of the requested size gets a coarser step
// for all its samples (spec/bitstream.md §7): say so, since one extreme sample (a depth near 0
// in a given map) can cost the whole plane its precision.
void warn_coarse_delta_steps(int frame, const std::vector<ReferenceView>& views,
                             double requested_step, double precision_px) {
  if (requested_step <= 0) return;
  for (const ReferenceView& v : views) {
    double low = INFINITY, high = -INFINITY;
    for (std::size_t i = 0; i < v.delta.size(); ++i) {
      const float d = v.delta.data()[i];
      if (std::isfinite(d)) low = std::min(low, double(d)), high = std::max(high, double(d));
    }
    const double step = (high - low) / 65535;
    if (!(step > requested_step)) continue;
    std::fprintf(stderr,
                 "stereocast-enc: warning: frame %d, view '%s': δ spans %g..%g, so its step is "
                 "%g, coarser than the %g that --delta-precision %g asks for (errors up to %.3g "
                 "px of disparity)\n",
                 frame, v.name.c_str(), low, high, step, requested_step, precision_px,
                 precision_px * step / requested_step);
  }
}
#endif

// Encodes every frame and writes the outputs; returns the exit code.
int run(const ToolOptions& o, const TextureChoice& texture, FeatureKind features) {
  const auto start = std::chrono::steady_clock::now();
  Result<FrameSources> found = find_frames(o.input);
  if (!found.ok())
    return report(found.status().code() == ErrorCode::kInvalidArgument ? kUsage : kUnreadable,
                  found.status());
  const FrameSources& sources = *found;
  const std::vector<std::string> inputs = input_files(o, sources);
  for (const auto& [output, what] : {std::pair{o.output, "-o"}, {o.dump_matches, "--dump-matches"}})
    if (Status s = check_not_an_input(output, what, inputs); !s.ok()) return report(kUsage, s);
  Result<Cameras> cameras = Status(ErrorCode::kInvalidArgument, "unreachable");
  EncoderOptions options;
  options.features = features;
  options.threads = o.threads;
#ifdef STEREOCAST_HAVE_BITSTREAM
  StreamOptions stream_options;
  stream_options.texture = texture.jpeg ? TextureCoding::kJpeg : TextureCoding::kLossless;
  stream_options.jpeg_quality = texture.quality;
  std::optional<StreamWriter> writer;  // made once the cameras (and so δ's scale) are known
#else
  (void)texture;
#endif
  RunTotals totals;
  std::string matches_csv = "frame,left_x,left_y,right_x,right_y\n";
  std::string size_text;
  for (int index = 0; index < static_cast<int>(sources.left_frames.size()); ++index) {
    if (index == 0) {
      // The cameras come from the first frame's size (or the rig), read from its header.
      Result<ImageFileInfo> probe = probe_image(sources.left_frames[0]);
      if (!probe.ok()) return report(exit_code_of(probe.status()), probe.status());
      cameras = load_cameras(o.input, probe->width, probe->height, !o.input.right.empty());
      if (!cameras.ok()) return report(exit_code_of(cameras.status()), cameras.status());
      if (probe->has_alpha)
        std::fprintf(stderr,
                     "stereocast-enc: %s has an alpha channel: it is ignored (the texture is "
                     "the colour as stored, not composited over black)\n",
                     sources.left_frames[0].c_str());
#ifdef STEREOCAST_HAVE_BITSTREAM
      // δ is quantised so that its error, as disparity between the pair, stays within the
      // requested precision (a lone view has no pair: the finest step that covers its range).
      if (cameras->right && o.delta_precision_px > 0)
        stream_options.delta_step =
            delta_step_for_disparity(cameras->left.view, cameras->baseline, o.delta_precision_px);
      writer.emplace(stream_options);
#endif
      if (!cameras->from_rig)
        std::fprintf(stderr,
                     "stereocast-enc: no rig: the pair is taken as rectified, f = image "
                     "width, principal point at the centre, right camera 1 unit to the "
                     "right (rectified from its matches if their rows do not line up)\n");
    }
    Result<LoadedFrame> frame = load_frame(o.input, sources, *cameras, index);
    if (!frame.ok()) return report(exit_code_of(frame.status()), frame.status());
    EncodeDiagnostics diagnostics;
    auto views = encode_frame(frame->left, frame->right, options, &diagnostics);
    for (const std::string& note : diagnostics.notes) std::fprintf(stderr, "%s\n", note.c_str());
    if (!views.ok()) return report(exit_code_of(views.status()), views.status());
    report_slow_stages(index, diagnostics.times);
    add_times(totals.times, diagnostics.times);
    if (diagnostics.matches.matches > 0)
      std::fprintf(stderr, "frame %d: %d matches, %d inliers, residual %.3f px, disparity %g..%g\n",
                   index, diagnostics.matches.matches, diagnostics.matches.inliers,
                   diagnostics.matches.residual_px, diagnostics.matches.disparity_min,
                   diagnostics.matches.disparity_max);
    append_matches(matches_csv, index, diagnostics.matches);
    if (!o.dump_delta.empty()) {
      const Status dumped = dump_deltas(
          o.dump_delta, *views, sources.sequence ? std::optional(index) : std::nullopt, inputs);
      if (!dumped.ok())
        return report(dumped.code() == ErrorCode::kInvalidArgument ? kUsage : kOutputFailure,
                      dumped);
    }
    size_text = std::to_string(views->front().texture.width()) + "x" +
                std::to_string(views->front().texture.height());
#ifdef STEREOCAST_HAVE_BITSTREAM
    warn_coarse_delta_steps(index, *views, stream_options.delta_step, o.delta_precision_px);
    AccessUnit unit;
    unit.index = static_cast<std::uint64_t>(index);
    unit.timestamp = std::llround(index / o.fps * stream_options.time_base.denominator /
                                  stream_options.time_base.numerator);
    unit.views = std::move(views).value();
    const auto coding_start = std::chrono::steady_clock::now();
    const Status added = writer->add(unit);
    totals.coding +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - coding_start).count();
    if (!added.ok()) return report(kInconsistent, added);
#endif
    ++totals.units;
  }
  if (!o.dump_matches.empty())
    if (const int code = write_text_file(o.dump_matches, matches_csv); code != kOk) return code;
  const int view_count = o.input.right.empty() ? 1 : 2;
  if (!o.output.empty()) {
#ifdef STEREOCAST_HAVE_BITSTREAM
    const auto coding_start = std::chrono::steady_clock::now();
    const std::vector<std::uint8_t> bytes = writer->finish();
    totals.coding +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - coding_start).count();
    totals.bytes = bytes.size();
    if (const Status written = write_stream_file(o.output, bytes); !written.ok())
      return report(kOutputFailure, written);
#else
    return report(kOutputFailure, Status(ErrorCode::kUnsupportedFormat,
                                         "this build has no bitstream library: use --dump-delta"));
#endif
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // With the stream on standard output, the summary goes to standard error.
  std::FILE* summary = o.output == "-" ? stderr : stdout;
  std::fprintf(summary,
               "stereocast-enc: %d unit(s), %d view(s) %s, %zu bytes, %.2f s (features %.2f, "
               "matching %.2f, densification %.2f, conversion %.2f, coding %.2f)\n",
               totals.units, view_count, size_text.c_str(), totals.bytes, seconds,
               totals.times.features, totals.times.matching, totals.times.densification,
               totals.times.conversion, totals.coding);
  return std::fflush(summary) == 0 ? kOk : kOutputFailure;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stereocast-enc: a stereo pair (or one view with its δ) to a .scast stream"};
  app.footer(
      std::string(
          "Examples:\n"
          "  stereocast-enc --left im2.png --right im6.png -o cones.scast\n"
          "  stereocast-enc --left im2.png --right im6.png --disparity-left disp2.pgm \\\n"
          "      --disparity-right disp6.pgm --disparity-scale 4 -o cones_gt.scast\n"
          "  stereocast-enc --left left.png --right right.png --rig rig.json \\\n"
          "      --delta-left left_delta.exr --delta-right right_delta.exr -o scene.scast\n") +
      kExitCodeTable);
  app.set_version_flag("--version", std::string("stereocast-enc ") + STEREOCAST_VERSION);
  ToolOptions o;
  app.add_option("--left", o.input.left, "left image, or a numbered sequence (left_%04d.png)")
      ->required();
  app.add_option("--right", o.input.right, "right image or sequence (absent: a single view)");
  app.add_option("--rig", o.input.rig, "rig file (spec/rig.md): cameras 0 and 1 for left, right");
  add_known_map_options(app, "left", o.input.known_left);
  add_known_map_options(app, "right", o.input.known_right);
  app.add_option("--disparity-scale", o.input.disparity_scale,
                 "disparity = file value / S (Middlebury 8-bit maps: 4)")
      ->check(finite_in(1e-9, 1e9));
  app.add_option("--disparity-unknown", o.input.disparity_unknown,
                 "file value meaning unknown disparity (default 0)");
  app.add_option("-o,--output", o.output, "output stream (.scast; '-' = standard output)");
  app.add_option("--texture", o.texture, "lossless | jpeg:QUALITY (1..100)");
  app.add_option("--features", o.features, "sift | orb | akaze");
  app.add_option("--fps", o.fps, "frame rate of sequences")->check(finite_in(1e-3, 1e6));
  app.add_option("--dump-delta", o.dump_delta, "write DIR/<camera name>.exr (channel 'delta')");
  app.add_option("--dump-matches", o.dump_matches,
                 "write the inlier matches as CSV: frame,left_x,left_y,right_x,right_y");
  app.add_option("--threads", o.threads, "worker threads (0 = all); output identical for any N")
      ->check(CLI::NonNegativeNumber);
  app.add_option(
         "--delta-precision", o.delta_precision_px,
         "largest δ quantisation error, as disparity in pixels between the pair (0: finest)")
      ->check(finite_in(0, 100))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }
  TextureChoice texture;
  FeatureKind features = FeatureKind::kSift;
  if (!parse_texture(o.texture, texture) || !parse_features(o.features, features))
    return report(kUsage, Status(ErrorCode::kInvalidArgument,
                                 "--texture takes lossless or jpeg:1..100, --features "
                                 "sift, orb or akaze"));
  if (o.output.empty() && o.dump_delta.empty())
    return report(kUsage,
                  Status(ErrorCode::kInvalidArgument, "give -o FILE (or --dump-delta DIR)"));
  return run(o, texture, features);
}
