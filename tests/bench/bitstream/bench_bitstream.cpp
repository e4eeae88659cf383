// Reading one 1920x1080 view (parse, CRC, decode texture and δ), for each plane coding; and
// the video profile at 1080p30 stereo: decoding one unit, sustained playback through the
// Decoder, and encoding per x265 preset.
//
// The intra content is the procedural conformance scene at full HD: textured, with a slanted δ
// floor, a nearer box and unknown samples. The video programme is one second (30 units) of the
// photo-textured synthetic sequence (Cones' im2 and Tsukuba's view1 from $STEREOCAST_DATA,
// default ../shared/data) with exact δ, or of the procedural "boxes" sequence without them;
// the table says which.
//
// The table at the end gives each benchmark's median over repetitions (5 unless
// --benchmark_repetitions says otherwise), its process CPU time (every thread's, so above wall
// time where the work runs in parallel) and, for the video rows, frames per second.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "../bench_report.h"
#include "conformance_scene.h"
#include "stereocast/bitstream.h"
#include "stereocast/decoder.h"
#include "stereocast/image_io.h"
#include "stereocast/process_memory.h"
#include "stereocast/synth_sequence.h"

namespace {

using namespace stereocast;

std::vector<std::uint8_t> full_hd_stream(TextureCoding coding, Predictor predictor) {
  StreamOptions o;
  o.texture = coding;
  o.texture_predictor = o.delta_predictor = predictor;
  StreamWriter w(o);
  AccessUnit unit = conformance::make_unit(1920, 1080, 1, 0, 0);
  if (!w.add(unit).ok()) std::abort();
  return w.finish();
}

void read_view(benchmark::State& state, TextureCoding coding, Predictor predictor) {
  const std::vector<std::uint8_t> bytes = full_hd_stream(coding, predictor);
  for (auto _ : state) {
    Result<DecodedStream> s = read_stream(bytes);
    if (!s.ok() || s->units.size() != 1) state.SkipWithError("decode failed");
    benchmark::DoNotOptimize(s);
  }
  state.counters["stream_bytes"] = double(bytes.size());
  state.SetBytesProcessed(std::int64_t(state.iterations()) * 1920 * 1080 * 7);  // RGB + f32 δ
}

// ---- The video profile at 1080p30 stereo.

constexpr int kWidth = 1920, kHeight = 1080, kUnits = 30;
constexpr double kFps = 30;

struct Programme {
  std::string content;
  std::vector<AccessUnit> units;    // the input, exact δ
  std::vector<std::uint8_t> bytes;  // coded at the video defaults (CRF 28, GOP 1 s, medium)
};

StreamOptions video_options(const std::string& preset) {
  StreamOptions o;
  VideoOptions v;
  v.frame_rate = kFps;
  v.preset = preset;
  o.video = v;
  return o;
}

synth::Sequence sequence_for_bench(std::string& content) {
  const char* env = std::getenv("STEREOCAST_DATA");
  const std::string data = env ? env : "../shared/data";
  synth::SequenceOptions options;
  options.width = kWidth;
  for (const char* file : {"/middlebury2003/cones/im2.png", "/tsukuba/view1.png"})
    if (std::filesystem::exists(data + file))
      options.photos.push_back(read_image(data + file).value());
  content = options.photos.size() == 2 ? "photo sequence" : "boxes sequence (no photographs)";
  if (options.photos.size() != 2) options.photos.clear();
  return synth::make_sequence(options.photos.empty() ? "boxes" : "photo", options).value();
}

Programme make_programme() {
  Programme p;
  const synth::Sequence sequence = sequence_for_bench(p.content);
  for (int f = 0; f < kUnits; ++f) {
    const synth::Scene scene = synth::scene_at(sequence, f);
    const Result<std::vector<RigCamera>> rig = synth::rig_at(sequence, f, kWidth, kHeight);
    if (!rig.ok()) std::abort();
    AccessUnit unit;
    unit.index = std::uint64_t(f);
    unit.timestamp = std::llround(f * 90000 / kFps);
    for (const RigCamera& c : *rig) {
      synth::Rendering r = synth::render(scene, c.view);
      unit.views.push_back({c.name, c.view, std::move(r.colour), std::move(r.delta), {}});
    }
    p.units.push_back(std::move(unit));
  }
  StreamWriter w(video_options("medium"));
  for (const AccessUnit& u : p.units)
    if (!w.add(u).ok()) std::abort();
  p.bytes = w.finish();
  if (!w.status().ok()) std::abort();
  return p;
}

// Made on first use: the intra rows alone do not pay for it.
bool programme_made = false;
const Programme& programme() {
  static const Programme p = make_programme();
  programme_made = true;
  return p;
}

// One unit per iteration: both textures and both δ planes to the RGB and float planes a
// receiver renders from. The reader runs through the programme again and again (each pass is
// a new stream), so the median unit is a predicted one and the random-access unit counts once
// in 30. Each unit's planes are given back to the reader (StreamReader::recycle).
void decode_stereo_unit(benchmark::State& state) {
  const Programme& p = programme();
  StreamReader reader;
  for (auto _ : state) {
    std::optional<DecodedUnit> unit = reader.next();
    if (!unit) {
      reader.push(p.bytes);
      unit = reader.next();
    }
    if (!unit || unit->unit.views.size() != 2) state.SkipWithError("decode failed");
    benchmark::DoNotOptimize(unit);
    // As a receiver does once a unit is shown (the Decoder does it itself).
    if (unit)
      for (ReferenceView& v : unit->unit.views) {
        reader.recycle(std::move(v.texture));
        reader.recycle(std::move(v.delta));
      }
  }
}

// The whole programme through the Decoder on 2 threads, one stereo frame (the bench scene's
// eyes, 0.13 units in from each reference) synthesised per unit. `steady`: one Decoder for
// every pass, fed the programme again each time (a long programme of 1 s streams one after
// another, spec/track.md), so a pass sees the decoder's planes, pools and HEVC decoders' buffers
// as a receiver does after its first second; otherwise each pass starts a new Decoder and pays
// for its start-up (the first second a receiver plays).
void playback_stereo(benchmark::State& state, const SynthesisOptions& synthesis, bool steady) {
  const Programme& p = programme();
  const View eyes[] = {View::pinhole(kWidth, kHeight, kWidth, {0.08, 0.04, 0.1}).value(),
                       View::pinhole(kWidth, kHeight, kWidth, {0.92, 0.04, 0.1}).value()};
  DecoderOptions options;
  options.threads = 2;
  options.synthesis = synthesis;
  std::optional<Decoder> kept;
  WarpedImage out[2];
  const auto pass = [&](Decoder& decoder) {
    decoder.push(p.bytes);
    if (!steady) decoder.close();
    int units = 0;
    while (decoder.next_unit().value_or(false)) {
      decoder.render(eyes, out);
      ++units;
    }
    if (units != kUnits) state.SkipWithError("playback lost units");
  };
  if (steady) {
    kept.emplace(options);
    pass(*kept);  // the start-up, not timed
  }
  for (auto _ : state) {
    if (steady) {
      pass(*kept);
    } else {
      Decoder decoder(options);
      pass(decoder);
    }
    benchmark::DoNotOptimize(out[0].colour.data());
  }
}

// The programme's 30 stereo units coded at CRF 28, GOP 1 s, by `preset` (four x265 encoders,
// each with x265's own thread choice).
void encode_stereo(benchmark::State& state, const std::string& preset) {
  const Programme& p = programme();
  std::size_t bytes = 0;
  for (auto _ : state) {
    StreamWriter w(video_options(preset));
    for (const AccessUnit& u : p.units)
      if (!w.add(u).ok()) state.SkipWithError("encode failed");
    bytes = w.finish().size();
  }
  state.counters["Mbit_per_s"] = 8.0 * double(bytes) * kFps / kUnits / 1e6;
}

// ---- The table.

class MedianTable : public bench::MedianReporter {
 public:
  void print() const {
    if (programme_made)
      std::printf("\nvideo programme: %s, %dx%d, %d units at %.0f fps\n",
                  programme().content.c_str(), kWidth, kHeight, kUnits, kFps);
    std::printf("\n");
    std::printf(
        "| benchmark | median wall ms | median CPU ms | frames/s |\n|---|---:|---:|---:|\n");
    for (const Median& r : medians()) {
      const double frames = r.name.find("decode_stereo_unit") != std::string::npos ? 1
                            : r.name.find("1920x1080/") == 0                       ? kUnits
                                                                                   : 0;
      const std::string rate = frames > 0 ? std::to_string(frames * 1000 / r.wall_ms) : "";
      std::printf("| %s | %.2f | %.2f | %s |\n", r.name.c_str(), r.wall_ms, r.cpu_ms,
                  rate.empty() ? "" : rate.substr(0, rate.find('.') + 2).c_str());
    }
  }
};

void register_all() {
  const auto intra = [](const char* name, TextureCoding c, Predictor p) {
    benchmark::RegisterBenchmark(name, [c, p](benchmark::State& s) { read_view(s, c, p); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MeasureProcessCPUTime();
  };
  intra("BM_ReadView_LosslessMed", TextureCoding::kLossless, Predictor::kMed);
  intra("BM_ReadView_LosslessLeft", TextureCoding::kLossless, Predictor::kLeft);
  intra("BM_ReadView_LosslessNone", TextureCoding::kLossless, Predictor::kNone);
  intra("BM_ReadView_Jpeg", TextureCoding::kJpeg, Predictor::kMed);
  // The reader decodes a unit's four pictures at once, one thread each (the library's choice).
  benchmark::RegisterBenchmark("1920x1080/decode_stereo_unit_threads_2", decode_stereo_unit)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->MeasureProcessCPUTime();
  // Whole programmes: one pass per repetition, three repetitions (a pass takes seconds).
  const auto programme_row = [](const std::string& name, auto&& body) {
    benchmark::RegisterBenchmark(name.c_str(), body)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MeasureProcessCPUTime()
        ->Iterations(1)
        ->Repetitions(3);
  };
  programme_row("1920x1080/playback_stereo_threads_2",
                [](benchmark::State& s) { playback_stereo(s, SynthesisOptions{}, false); });
  programme_row("1920x1080/playback_stereo_real_time_threads_2",
                [](benchmark::State& s) { playback_stereo(s, real_time_synthesis(), false); });
  programme_row("1920x1080/playback_stereo_real_time_steady_threads_2",
                [](benchmark::State& s) { playback_stereo(s, real_time_synthesis(), true); });
  for (const std::string preset : {"ultrafast", "veryfast", "medium"})
    programme_row("1920x1080/encode_stereo_" + preset,
                  [preset](benchmark::State& s) { encode_stereo(s, preset); });
}

}  // namespace

int main(int argc, char** argv) {
  stereocast::keep_freed_memory();  // frame after frame: process_memory.h
  std::vector<char*> args{argv[0]};
  std::string repetitions = "--benchmark_repetitions=5";
  std::string aggregates = "--benchmark_report_aggregates_only=true";
  args.push_back(repetitions.data());
  args.push_back(aggregates.data());
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);  // the command line overrides
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  register_all();
  MedianTable table;
  benchmark::RunSpecifiedBenchmarks(&table);
  table.print();
  benchmark::Shutdown();
  return 0;
}
