// The encoder on a 1920x1080 synthetic pair with disparities up to 192 px: wall time per
// stage (features, matching, densification, conversion, coding) and the process's peak
// memory. Run with --benchmark_repetitions=5 for the median.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>

#include "stereocast/bitstream.h"
#include "stereocast/encoder.h"
#include "stereocast/process_memory.h"
#include "stereocast/synth.h"

namespace {

using namespace stereocast;

constexpr int kWidth = 1920, kHeight = 1080;
constexpr double kMaxDisparity = 192;

struct BenchPair {
  ViewInput left, right;
  double max_disparity = 0;
};

// The "occluders" scene from a rig whose baseline puts the nearest point at 192 px.
const BenchPair& bench_pair() {
  static const BenchPair pair = [] {
    const synth::Scene scene = synth::make_scene("occluders").value();
    const View probe = View::pinhole(kWidth, kHeight, kWidth, {0, 0, 0}).value();
    const synth::Rendering first = synth::render(scene, probe);
    float max_delta = 0;
    for (std::size_t i = 0; i < first.delta.size(); ++i)
      max_delta = std::max(max_delta, first.delta.data()[i]);
    const double baseline = kMaxDisparity / (kWidth * double(max_delta));
    const View right_view = View::pinhole(kWidth, kHeight, kWidth, {baseline, 0, 0}).value();
    const synth::Rendering second = synth::render(scene, right_view);
    return BenchPair{{RigCamera{"left", probe, {}, {}}, first.colour, {}},
                     {RigCamera{"right", right_view, {}, {}}, second.colour, {}},
                     kWidth * baseline * max_delta};
  }();
  return pair;
}

double peak_memory_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// range(0): threads; range(1): the preset (EncoderPreset's order: best, balanced, live).
void BM_Encode1080p(benchmark::State& state) {
  const BenchPair& pair = bench_pair();
  EncoderOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.preset = static_cast<EncoderPreset>(state.range(1));
  StageTimes total;
  double coding = 0;
  for (auto _ : state) {
    EncodeDiagnostics diagnostics;
    auto views = encode_frame(pair.left, pair.right, options, &diagnostics);
    if (!views.ok()) {
      state.SkipWithError(views.status().to_string().c_str());
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    StreamWriter writer{StreamOptions{}};
    AccessUnit unit;
    unit.views = std::move(views).value();
    if (!writer.add(unit).ok()) {
      state.SkipWithError("stream writer refused the unit");
      return;
    }
    benchmark::DoNotOptimize(writer.finish());
    coding += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    total.features += diagnostics.times.features;
    total.matching += diagnostics.times.matching;
    total.densification += diagnostics.times.densification;
    total.conversion += diagnostics.times.conversion;
  }
  const double n = double(state.iterations());
  state.counters["features_s"] = total.features / n;
  state.counters["matching_s"] = total.matching / n;
  state.counters["densification_s"] = total.densification / n;
  state.counters["conversion_s"] = total.conversion / n;
  state.counters["coding_s"] = coding / n;
  state.counters["max_disparity_px"] = pair.max_disparity;
  state.counters["peak_MiB"] = peak_memory_mib();
}
BENCHMARK(BM_Encode1080p)
    ->ArgNames({"threads", "preset"})
    ->Args({2, int(EncoderPreset::kBest)})
    ->Args({1, int(EncoderPreset::kBest)})
    ->Args({2, int(EncoderPreset::kBalanced)})
    ->Args({2, int(EncoderPreset::kLive)})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  stereocast::keep_freed_memory();  // as stereocast-enc runs: process_memory.h
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
