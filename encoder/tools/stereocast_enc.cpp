// stereocast-enc: a stereo pair (or a single view with its δ) to a .scast stream.
//
// Exit codes (stable; scripts may rely on them):
//   0  success
//   1  usage error (bad or missing options, a bad file pattern, an output that would
//      overwrite an input, --start past the end, --timestamps with a video)
//   2  unreadable input (a file that is missing, a directory, or not an image/map/rig/video
//      we read; a video without a video stream or whose decoder fails; a timestamps file that
//      does not parse; an image or video beyond the size limits)
//   3  inconsistent input (sizes that differ, left and right of different frame counts or
//      rates, a packing that does not divide the picture, a rig that does not fit the images
//      or whose lens model folds within them,
//      a pair that cannot be rectified or is too small to match, a lone view without δ, a
//      video-profile programme whose times give more than 1000 frames/s)
//   4  too few matches (a textureless pair, or two images of different scenes)
//   5  output failure (the stream or a --dump-* file cannot be written)
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string>

#include "enc_inputs.h"
#include "enc_video_options.h"
#include "finite_option.h"
#include "stereocast/encoder.h"
#include "stereocast/image_io.h"
#include "stereocast/occlusion_layer.h"
#include "stereocast/process_memory.h"
#include "stereocast/sequence_encoder.h"
#ifdef STEREOCAST_HAVE_BITSTREAM
#include "enc_output.h"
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
  std::string output, dump_delta, dump_matches, texture = "lossless",
                                                features;  // empty: the preset's
  std::string packing, container, send_log;
  double delta_precision_px = 0.05;
  int threads = 0;
  tools::VideoFlags video;
  std::vector<double> zone;  // x0 y0 z0 x1 y1 z1: the declared viewing zone (spec §8.1)
  std::string preset = "best";
  bool correspondences = false;  // the video profile: keep the sparse matches in the stream
  // Each view's occlusion layer (spec/bitstream.md §8.2): "" none, "inpainted" or "seen".
  std::string occlusion_layer;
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

struct RunTotals {
  StageTimes times;
  double coding = 0;
  std::size_t bytes = 0;
  int units = 0;
  double kept = 0;        // Σ over frames of the share of δ kept from the previous frame
  double occlusion = 0;   // seconds spent on occlusion layers
  double remembered = 0;  // Σ over units of the share of layer samples from earlier frames
  std::uint64_t occlusion_samples = 0, samples = 0;
};

void add_times(StageTimes& total, const StageTimes& t) {
  total.features += t.features;
  total.matching += t.matching;
  total.densification += t.densification;
  total.conversion += t.conversion;
}

void report_slow_stages(std::int64_t frame, const StageTimes& t) {
  const std::pair<const char*, double> stages[] = {{"features", t.features},
                                                   {"matching", t.matching},
                                                   {"densification", t.densification},
                                                   {"conversion", t.conversion}};
  for (const auto& [name, seconds] : stages)
    if (seconds >= 1.0)
      std::fprintf(stderr, "frame %lld: %s %.2f s\n", static_cast<long long>(frame), name, seconds);
}

int write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) return report(kOutputFailure, Status(ErrorCode::kIoError, "cannot write " + path));
  return kOk;
}

#ifdef STEREOCAST_HAVE_BITSTREAM
// A δ plane whose range needs more than 65536 steps of the requested size gets a coarser step
// for all its samples (spec/bitstream.md §7): say so, since one extreme sample (a depth near 0
// in a given map) can cost the whole plane its precision.
void warn_coarse_delta_steps(std::int64_t frame, const std::vector<ReferenceView>& views,
                             double requested_step, double precision_px) {
  if (requested_step <= 0) return;
  for (const ReferenceView& v : views) {
    const double step = delta_step_for_plane(v.delta, requested_step);
    if (!(step > requested_step)) continue;
    std::fprintf(stderr,
                 "stereocast-enc: warning: frame %lld, view '%s': the range of its δ needs a step "
                 "of %g, coarser than the %g that --delta-precision %g asks for (errors up to "
                 "%.3g px of disparity; a few extreme samples widen the range)\n",
                 static_cast<long long>(frame), v.name.c_str(), step, requested_step, precision_px,
                 precision_px * step / requested_step);
  }
}
#endif

// "12/95 frames, 1.31 frames/s, 1 min 3 s left", at most every few seconds and at the end.
class Progress {
 public:
  explicit Progress(std::int64_t total) : total_(total) {}
  void frame_done() {
    ++done_;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const bool last = done_ == total_;
    if (total_ == 1 || (!last && std::chrono::duration<double>(now - shown_).count() < 5)) return;
    shown_ = now;
    const double rate = double(done_) / std::max(elapsed, 1e-9);
    std::string line = "stereocast-enc: " + std::to_string(done_);
    if (total_ > 0) line += "/" + std::to_string(total_);
    char text[96];
    std::snprintf(text, sizeof text, " frames, %.2f frames/s", rate);
    line += text;
    if (total_ > 0 && !last) {
      const long left = std::lround(double(total_ - done_) / rate);
      line += left >= 60 ? ", " + std::to_string(left / 60) + " min " + std::to_string(left % 60) +
                               " s left"
                         : ", " + std::to_string(left) + " s left";
    }
    std::fprintf(stderr, "%s\n", line.c_str());
  }

 private:
  std::int64_t total_, done_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), shown_ = start_;
};

// Encodes every frame and writes the outputs; returns the exit code.
int run(const ToolOptions& o, const TextureChoice& texture, std::optional<FeatureKind> features) {
  const auto start = std::chrono::steady_clock::now();
  Result<FrameReader> opened = FrameReader::open(o.input);
  if (!opened.ok())
    return report(opened.status().code() == ErrorCode::kInvalidArgument
                      ? kUsage
                      : exit_code_of(opened.status()),
                  opened.status());
  FrameReader& reader = *opened;
  const std::vector<std::string> inputs = reader.files();
  for (const auto& [output, what] : {std::pair{o.output, "-o"}, {o.dump_matches, "--dump-matches"}})
    if (Status s = check_not_an_input(output, what, inputs); !s.ok()) return report(kUsage, s);
  Result<Cameras> cameras =
      load_cameras(o.input, reader.view_width(), reader.view_height(), reader.pair());
  if (!cameras.ok()) return report(exit_code_of(cameras.status()), cameras.status());
  if (reader.has_alpha())
    std::fprintf(stderr,
                 "stereocast-enc: %s has an alpha channel: it is ignored (the texture is "
                 "the colour as stored, not composited over black)\n",
                 reader.name().c_str());
  if (!cameras->from_rig)
    std::fprintf(stderr,
                 "stereocast-enc: no rig: the pair is taken as rectified, f = image "
                 "width, principal point at the centre, right camera 1 unit to the "
                 "right (rectified from its matches if their rows do not line up)\n");
  EncoderOptions options;
  options.features = features;
  options.preset =
      parse_encoder_preset(o.preset).value_or(EncoderPreset::kBest);  // CLI11 checked it
  options.threads = o.threads;
#ifdef STEREOCAST_HAVE_BITSTREAM
  StreamOptions stream_options;
  const double frame_rate = reader.frame_rate();
  Result<std::optional<VideoOptions>> video = tools::video_options_from(o.video, frame_rate);
  if (!video.ok()) return report(kUsage, video.status());
  // The video writer takes frame rates in (0, kMaxVideoFrameRate]: name where a rate beyond
  // it came from rather than let the writer refuse the first unit.
  if (video->has_value() && !(frame_rate > 0 && frame_rate <= kMaxVideoFrameRate)) {
    char rate[64];
    std::snprintf(rate, sizeof rate, "%.6g frames/s; the video profile takes at most %g",
                  frame_rate, kMaxVideoFrameRate);
    const std::string source =
        o.input.timestamps.empty()
            ? std::string("the input's frame rate is ")
            : "--timestamps " + o.input.timestamps + ": the frames' times give ";
    return report(kInconsistent, Status(ErrorCode::kInvalidArgument, source + rate));
  }
  stream_options.video = *video;
  if (video->has_value() && o.texture != "lossless")
    return report(kUsage, Status(ErrorCode::kInvalidArgument,
                                 "--texture is the intra profile's: the video profile codes "
                                 "textures as HEVC (--bitrate, --quality)"));
  stream_options.texture = texture.jpeg ? TextureCoding::kJpeg : TextureCoding::kLossless;
  stream_options.jpeg_quality = texture.quality;
  // δ is quantised so that its error, as disparity between the pair, stays within the
  // requested precision (a lone view has no pair: the finest step that covers its range).
  if (cameras->right && o.delta_precision_px > 0)
    stream_options.delta_step =
        delta_step_for_disparity(cameras->left.view, cameras->baseline, o.delta_precision_px);
  StreamWriter writer(stream_options);
  std::optional<ProgrammeOutput> output;
  if (!o.output.empty()) {
    Result<ProgrammeOutput> opened_output =
        ProgrammeOutput::open(o.output, o.container, o.send_log);
    if (!opened_output.ok())
      return report(
          opened_output.status().code() == ErrorCode::kInvalidArgument ? kUsage : kOutputFailure,
          opened_output.status());
    output.emplace(std::move(opened_output).value());
    if (output->live())
      std::fprintf(stderr, "stereocast-enc: sending live to %s as it is encoded\n",
                   o.output.c_str());
  }
#else
  (void)texture;
#endif
  RunTotals totals;
  // δ stays where the pictures did not change since the previous frame (sequence_encoder.h).
  SequenceEncoder sequence_encoder(options);
#ifdef STEREOCAST_HAVE_BITSTREAM
  if (stream_options.video && !o.occlusion_layer.empty())
    std::fprintf(stderr,
                 "stereocast-enc: note: occlusion layers are coded losslessly in every unit "
                 "(spec/bitstream.md §8.2); in the video profile they can outweigh the pictures "
                 "many times (docs/occlusion_layers.md)\n");
#endif
  // Layers remember, per still camera, the background earlier frames showed.
  OcclusionLayerOptions layer_options;
  layer_options.inpaint = o.occlusion_layer == "inpainted";
  OcclusionLayerSequence layer_sequence(layer_options);
  std::string matches_csv = "frame,left_x,left_y,right_x,right_y\n";
  std::string size_text;
  Progress progress(reader.total());
  std::set<std::string> said;  // the encoder's notes printed so far
  for (;;) {
    Result<std::optional<LoadedFrame>> frame = reader.next(*cameras);
    if (!frame.ok()) return report(exit_code_of(frame.status()), frame.status());
    if (!frame->has_value()) break;
    const LoadedFrame& input = **frame;
    const std::int64_t index = input.index;
    EncodeDiagnostics diagnostics;
    auto views = sequence_encoder.encode(input.left, input.right, &diagnostics);
    totals.kept += sequence_encoder.kept_fraction();
    for (const std::string& note : diagnostics.notes)  // each once, not once a frame
      if (said.insert(note).second) std::fprintf(stderr, "%s\n", note.c_str());
    if (!views.ok()) return report(exit_code_of(views.status()), views.status());
    report_slow_stages(index, diagnostics.times);
    add_times(totals.times, diagnostics.times);
    if (diagnostics.matches.matches > 0)
      std::fprintf(stderr,
                   "frame %lld: %d matches, %d inliers, residual %.3f px, disparity %g..%g\n",
                   static_cast<long long>(index), diagnostics.matches.matches,
                   diagnostics.matches.inliers, diagnostics.matches.residual_px,
                   diagnostics.matches.disparity_min, diagnostics.matches.disparity_max);
    append_matches(matches_csv, index, diagnostics.matches);
    if (!o.dump_delta.empty()) {
      const Status dumped = dump_deltas(
          o.dump_delta, *views, reader.sequence() ? std::optional(index) : std::nullopt, inputs);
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
    // The reader's times are in 1/90000 s, the stream's default time base.
    static_assert(TimeBase{}.numerator == 1 && TimeBase{}.denominator == 90000);
    unit.timestamp = input.timestamp;
    unit.views = std::move(views).value();
    // A broadcast leaves the sparse matches out unless asked: ~18 bytes each, 500 a view, are
    // about 3 Mbit/s at 20 units/s, more than a video-profile programme's δ.
    if (stream_options.video && !o.correspondences)
      for (ReferenceView& v : unit.views) v.correspondences.clear();
    if (o.zone.size() == 6)
      unit.zone = ViewingZone{{o.zone[0], o.zone[1], o.zone[2]}, {o.zone[3], o.zone[4], o.zone[5]}};
    if (!o.occlusion_layer.empty()) {
      const auto layer_start = std::chrono::steady_clock::now();
      if (const Status layered = layer_sequence.add(unit); !layered.ok())
        return report(kInconsistent, layered);
      totals.remembered += layer_sequence.remembered_fraction();
      totals.occlusion +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - layer_start).count();
      for (const ReferenceView& v : unit.views) {
        totals.samples += v.delta.size();
        if (!v.occlusion) continue;
        for (std::size_t i = 0; i < v.occlusion->delta.size(); ++i)
          totals.occlusion_samples += !std::isnan(v.occlusion->delta.data()[i]);
      }
    }
    const auto coding_start = std::chrono::steady_clock::now();
    const Status added = writer.add(unit);
    totals.coding +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - coding_start).count();
    if (!added.ok()) return report(kInconsistent, added);
    if (output)
      if (const Status sent = output->after_add(writer); !sent.ok())
        return report(kOutputFailure, sent);
#endif
    ++totals.units;
    progress.frame_done();
  }
  if (!o.dump_matches.empty())
    if (const int code = write_text_file(o.dump_matches, matches_csv); code != kOk) return code;
  const int view_count = reader.pair() ? 2 : 1;
  if (!o.output.empty()) {
#ifdef STEREOCAST_HAVE_BITSTREAM
    const auto coding_start = std::chrono::steady_clock::now();
    const Result<std::uint64_t> bytes = output->finish(writer);
    if (!bytes.ok()) return report(kOutputFailure, bytes.status());
    totals.coding +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - coding_start).count();
    totals.bytes = *bytes;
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
  if (!o.occlusion_layer.empty())
    std::fprintf(
        summary,
        "stereocast-enc: occlusion layers: %llu samples, %.1f%% of the views' pixels, %.1f%% "
        "of them remembered from earlier frames, %.2f s\n",
        static_cast<unsigned long long>(totals.occlusion_samples),
        totals.samples ? 100.0 * double(totals.occlusion_samples) / double(totals.samples) : 0.0,
        totals.units ? 100.0 * totals.remembered / totals.units : 0.0, totals.occlusion);
  if (totals.units > 1 && totals.kept > 0)
    std::fprintf(
        summary,
        "stereocast-enc: δ kept from the previous frame where nothing changed: %.1f%% of pixels\n",
        100.0 * totals.kept / (totals.units - 1));
  return std::fflush(summary) == 0 ? kOk : kOutputFailure;
}

}  // namespace

int main(int argc, char** argv) {
  stereocast::keep_freed_memory();  // frame after frame: process_memory.h
  CLI::App app{"stereocast-enc: a stereo pair (or one view with its δ) to a .scast stream"};
  app.footer(
      std::string(
          "Inputs: an image, a numbered sequence (left_%04d.png: %d or %0Nd, %% for a '%'), or\n"
          "a video (any file not named as a still image: .mp4, .mkv, .mov, ... through FFmpeg).\n"
          "Grey becomes R = G = B; 16-bit samples are rounded to 8 bits as round(v*255/65535).\n"
          "Timestamps: a video's own; for sequences --timestamps, else frame / --fps.\n"
          "A rig camera with a lens \"distortion\" is undistorted onto its ideal camera first.\n"
          "\n"
          "Examples:\n"
          "  stereocast-enc --left im2.png --right im6.png -o cones.scast\n"
          "  stereocast-enc --left im2.png --right im6.png --disparity-left disp2.pgm \\\n"
          "      --disparity-right disp6.pgm --disparity-scale 4 -o cones_gt.scast\n"
          "  stereocast-enc --left left.png --right right.png --rig rig.json \\\n"
          "      --delta-left left_delta.exr --delta-right right_delta.exr -o scene.scast\n"
          "  stereocast-enc --left L.mp4 --right R.mp4 --start 100 --frames 50 -o clip.scast\n"
          "  stereocast-enc --frame-packed programme.mkv --packing sbs-half --rig rig.json \\\n"
          "      -o programme.scast\n"
          "  stereocast-enc --left 'euroc/left/%06d.png' --right 'euroc/right/%06d.png' \\\n"
          "      --rig euroc/rig.json --timestamps euroc/timestamps.csv -o euroc.scast\n") +
      kExitCodeTable);
  app.set_version_flag("--version", std::string("stereocast-enc ") + STEREOCAST_VERSION);
  ToolOptions o;
  auto* left = app.add_option("--left", o.input.left,
                              "left image, numbered sequence (left_%04d.png) or video");
  auto* right =
      app.add_option("--right", o.input.right, "right image, sequence or video (absent: one view)");
  auto* packed = app.add_option("--frame-packed", o.input.frame_packed,
                                "one image, sequence or video holding both views (with --packing)");
  auto* packing = app.add_option("--packing", o.packing,
                                 "sbs | sbs-half (left view on the left) | tab | tab-half (left "
                                 "view on top); -half views are stretched back to full size");
  packed->excludes(left)->excludes(right)->needs(packing);
  packing->needs(packed);
  app.add_option("--rig", o.input.rig,
                 "rig file (spec/rig.md): cameras 0 and 1 for left, right (full-size views); "
                 "lens distortion is undone");
  app.add_option("--start", o.input.start, "first frame to encode (0-based)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  app.add_option("--frames", o.input.frames, "encode at most N frames")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40));
  app.add_option("--timestamps", o.input.timestamps,
                 "CSV frame,timestamp_ns (frame 0-based, as --start) for image sequences");
  add_known_map_options(app, "left", o.input.known_left);
  add_known_map_options(app, "right", o.input.known_right);
  app.add_option("--disparity-scale", o.input.disparity_scale,
                 "disparity = file value / S (Middlebury 8-bit maps: 4)")
      ->check(finite_in(1e-9, 1e9));
  app.add_option("--disparity-unknown", o.input.disparity_unknown,
                 "file value meaning unknown disparity (default 0)");
  app.add_option("-o,--output", o.output,
                 "output: .scast, or a container by its extension (.ts, .mkv, .mp4), or a live "
                 "MPEG-TS to udp://HOST:PORT, rtp://HOST:PORT or srt://HOST:PORT sent as it is "
                 "encoded; '-' = standard output");
  app.add_option("--container", o.container,
                 "scast | ts | mkv | mp4: the output's container whatever its name");
  app.add_option("--send-log", o.send_log,
                 "containers: a CSV line per unit sent (index,pts,random_access,sent_us), for "
                 "measuring a live chain");
  app.add_option("--texture", o.texture, "lossless | jpeg:QUALITY (1..100)");
  app.add_option("--features", o.features,
                 "sift | orb | akaze (default: the preset's, orb for live, sift otherwise)");
  app.add_option("--preset", o.preset,
                 "δ estimation: best (every stage), balanced (no segment-plane repair), live "
                 "(coarser matching, no repairs): docs/encoder_presets.md")
      ->check(CLI::IsMember({"best", "balanced", "live"}))
      ->capture_default_str();
  tools::add_video_options(app, o.video);
  app.add_flag("--correspondences", o.correspondences,
               "video profile: keep the sparse correspondences in the stream (the intra profile "
               "always does)");
  app.add_option("--occlusion-layer", o.occlusion_layer,
                 "add to every view the background its depth edges hide, as far as a head in "
                 "the viewing zone (--zone, or the cameras' box widened by their baseline) can "
                 "uncover it (spec/bitstream.md §8.2): 'inpainted' (what the other camera saw, "
                 "inpainted where neither did) or 'seen' (what the other camera saw only)")
      ->check(CLI::IsMember({"inpainted", "seen"}));
  app.add_option("--zone", o.zone,
                 "declare the viewing zone: X0,Y0,Z0,X1,Y1,Z1, a box of eye positions in the rig's "
                 "frame that holds every camera centre (receivers may ease heads back into it)")
      ->delimiter(',')
      ->expected(6)
      ->check(finite_in(-1e6, 1e6));
  app.add_option("--fps", o.input.fps, "frame rate of image sequences without --timestamps")
      ->check(finite_in(1e-3, 1e6));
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
  // None: the preset's.
  const std::optional<FeatureKind> features =
      o.features.empty() ? std::nullopt : parse_feature_kind(o.features);
  if (!parse_texture(o.texture, texture) || (!o.features.empty() && !features))
    return report(kUsage, Status(ErrorCode::kInvalidArgument,
                                 "--texture takes lossless or jpeg:1..100, --features "
                                 "sift, orb or akaze"));
  if (o.input.left.empty() && o.input.frame_packed.empty())
    return report(kUsage, Status(ErrorCode::kInvalidArgument,
                                 "give --left (with --right for a pair) or --frame-packed"));
  if (!o.packing.empty() && !parse_packing(o.packing, o.input.packing))
    return report(kUsage,
                  Status(ErrorCode::kInvalidArgument,
                         "--packing takes sbs, sbs-half, tab or tab-half, not " + o.packing));
  if (o.output.empty() && o.dump_delta.empty())
    return report(kUsage,
                  Status(ErrorCode::kInvalidArgument, "give -o FILE (or --dump-delta DIR)"));
  return run(o, texture, features);
}
