#include "video_rd_sources.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "stereocast/encoder.h"
#include "stereocast/image_io.h"
#include "stereocast/rig_file.h"
#include "stereocast/sequence_encoder.h"
#include "stereocast/synth_sequence.h"

namespace stereocast::eval {
namespace {

void usage(const char* program) {
  std::fprintf(
      stderr,
      "usage: %s [DATA_DIR] [--size WxH] [--frames N] [--fps F] [--every K]\n"
      "       [--euroc-frames N] [--crf 22,27,32,37] [--preset P] [--no-ssim] [--threads N]\n"
      "       [--csv FILE] [--svg FILE]\n"
      "       %s --plot CSV --svg FILE   (the figure again from an earlier run's CSV)\n"
      "DATA_DIR defaults to ../shared/data. The defaults are CI's short clip (320x180, 20\n"
      "frames, every 2nd compared, 2 EuRoC frames at ~20 s of δ estimation each); the issue's\n"
      "target is for --size 1920x1080 (docs/video_rd.md).\n",
      program, program);
}

std::int64_t ticks_of(std::size_t frame, double fps) {  // the default 1/90000 s time base
  return std::llround(double(frame) * 90000.0 / fps);
}

double px_per_delta(const View& view, double baseline) { return baseline / norm(view.U()); }

}  // namespace

std::optional<Settings> parse_settings(int argc, char** argv) {
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    const auto value = [&]() { return std::string(argv[++i]); };
    if (a == "--no-ssim") {
      s.ssim = false;
    } else if (a == "--size" && has_value) {
      if (std::sscanf(value().c_str(), "%dx%d", &s.width, &s.height) != 2)
        return usage(argv[0]), std::nullopt;
    } else if (a == "--frames" && has_value) {
      s.frames = std::atoi(value().c_str());
    } else if (a == "--fps" && has_value) {
      s.fps = std::atof(value().c_str());
    } else if (a == "--every" && has_value) {
      s.every = std::atoi(value().c_str());
    } else if (a == "--euroc-frames" && has_value) {
      s.euroc_frames = std::atoi(value().c_str());
    } else if (a == "--crf" && has_value) {
      s.crfs.clear();
      std::stringstream list(value());
      for (std::string c; std::getline(list, c, ',');) s.crfs.push_back(std::atoi(c.c_str()));
    } else if (a == "--preset" && has_value) {
      s.preset = value();
    } else if (a == "--threads" && has_value) {
      s.threads = std::atoi(value().c_str());
    } else if (a == "--csv" && has_value) {
      s.csv = value();
    } else if (a == "--plot" && has_value) {
      s.plot_from = value();
    } else if (a == "--svg" && has_value) {
      s.svg = value();
    } else if (!a.starts_with("-") && i == 1) {
      s.data = a;
    } else {
      usage(argv[0]);
      return std::nullopt;
    }
  }
  // The interior leaves 16 px each side; HEVC pads anything smaller than 64 anyway.
  if (s.width < 64 || s.height < 64 || s.frames < 0 || !(s.fps > 0) || s.every < 1 ||
      s.euroc_frames < 0 || s.euroc_frames > 95 || s.threads < 1 || s.crfs.empty() ||
      std::any_of(s.crfs.begin(), s.crfs.end(), [](int c) { return c < 0 || c > 51; })) {
    usage(argv[0]);
    return std::nullopt;
  }
  return s;
}

Result<Source> photo_source(const Settings& settings) {
  synth::SequenceOptions options;
  for (const char* file : {"/middlebury2003/cones/im2.png", "/tsukuba/view1.png"}) {
    STEREOCAST_ASSIGN_OR_RETURN(Image photo, read_image(settings.data + file));
    options.photos.push_back(std::move(photo));
  }
  options.width = settings.width;
  STEREOCAST_ASSIGN_OR_RETURN(const synth::Sequence sequence,
                              synth::make_sequence("photo", options));
  Source s;
  s.name = "photo";
  s.width = settings.width, s.height = settings.height, s.fps = settings.fps;
  s.target_rate = 15e6 * double(s.width) * s.height / (1920.0 * 1080.0) * s.fps / 30;
  const double b = sequence.scene.baseline;
  for (const double alpha : {-0.25, 0.25, 0.5, 0.75, 1.25}) {
    STEREOCAST_ASSIGN_OR_RETURN(View view,
                                View::pinhole(s.width, s.height, s.width, {alpha * b, 0, 0}));
    char name[32];
    std::snprintf(name, sizeof name, "alpha_%+.2f", alpha);
    s.targets.push_back({name, view, alpha > 0 && alpha < 1});
  }
  for (int f = 0; f < settings.frames; ++f) {
    std::fprintf(stderr, "\rphoto: rendering frame %d of %d", f + 1, settings.frames);
    const synth::Scene scene = synth::scene_at(sequence, f);
    STEREOCAST_ASSIGN_OR_RETURN(const std::vector<RigCamera> rig,
                                synth::rig_at(sequence, f, s.width, s.height));
    AccessUnit unit;
    unit.index = std::uint64_t(f);
    unit.timestamp = ticks_of(std::size_t(f), s.fps);
    for (const RigCamera& camera : rig) {
      synth::Rendering r = synth::render(scene, camera.view);
      unit.views.push_back({camera.name, camera.view, std::move(r.colour), std::move(r.delta), {}});
    }
    s.px_per_delta = px_per_delta(unit.views[0].view, b);
    s.units.push_back(std::move(unit));
    std::vector<Image> truth;
    if (f % settings.every == 0)
      for (const Target& t : s.targets) truth.push_back(synth::render(scene, t.view).colour);
    s.truth.push_back(std::move(truth));
  }
  std::fprintf(stderr, "\n");
  return s;
}

Result<Source> euroc_source(const Settings& settings) {
  const std::string dir = settings.data + "/euroc_v1_01";
  STEREOCAST_ASSIGN_OR_RETURN(const std::vector<RigCamera> rig, read_rig_file(dir + "/rig.json"));
  if (rig.size() != 2) return Status(ErrorCode::kInvalidArgument, dir + "/rig.json: not a pair");
  Source s;
  s.name = "euroc";
  s.width = rig[0].view.width(), s.height = rig[0].view.height();
  s.fps = 20;  // EuRoC's cameras run at 20 Hz (timestamps.csv)
  EncoderOptions options;
  options.threads = settings.threads;
  // As stereocast-enc encodes a sequence: δ kept from the previous frame where nothing changed.
  SequenceEncoder encoder(options);
  double kept = 0;
  const double baseline = norm(rig[1].view.C() - rig[0].view.C());
  for (int f = 0; f < settings.euroc_frames; ++f) {
    std::fprintf(stderr, "\reuroc: estimating δ of frame %d of %d", f + 1, settings.euroc_frames);
    char name[32];
    std::snprintf(name, sizeof name, "/%06d.png", f);
    STEREOCAST_ASSIGN_OR_RETURN(Image left, read_image(dir + "/left" + name));
    STEREOCAST_ASSIGN_OR_RETURN(Image right, read_image(dir + "/right" + name));
    STEREOCAST_ASSIGN_OR_RETURN(std::vector<ReferenceView> views,
                                encode_frame({rig[0], std::move(left), {}},
                                             ViewInput{rig[1], std::move(right), {}}, options));
    if (s.targets.empty()) s.targets.push_back({"right", views[1].view, false});
    s.px_per_delta = px_per_delta(views[0].view, baseline);
    std::vector<Image> truth;
    if (f % settings.every == 0) truth.push_back(std::move(views[1].texture));
    s.truth.push_back(std::move(truth));
    AccessUnit unit;
    unit.index = std::uint64_t(f);
    unit.timestamp = ticks_of(std::size_t(f), s.fps);
    views[0].correspondences.clear();  // they name view 1, which this stream leaves out
    unit.views.push_back(std::move(views[0]));
    s.units.push_back(std::move(unit));
  }
  std::fprintf(stderr, "\n");
  char note[96];
  std::snprintf(note, sizeof note, "δ by SequenceEncoder, %.1f%% of it kept from the frame before",
                100 * kept / settings.euroc_frames);
  s.note = note;
  return s;
}

}  // namespace stereocast::eval
