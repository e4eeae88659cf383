// Warp benchmarks (issue 6): the memory floor, the plain Z-buffer reference warp, every warp
// path in its fast and plain versions, two references composited with holes filled, and a
// whole stereo frame on 1 and 2 threads, at 1920x1080 and at the paper's 1248x482 per eye.
//
// Every figure is the median over repetitions (5 unless --benchmark_repetitions says
// otherwise); the table printed at the end sets each one beside the memory floor and the
// Z-buffer reference measured in the same run, so the ratios hold on a noisy machine.
#include <benchmark/benchmark.h>

#include <array>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "bench_report.h"
#include "bench_scene.h"
#include "stereocast/composite.h"
#include "stereocast/receiver.h"
#include "warp_kernels.h"

namespace stereocast::bench {
namespace {

const BenchScene& scene_of_size(int width, int height) {
  static std::map<std::pair<int, int>, BenchScene> scenes;
  auto it = scenes.find({width, height});
  if (it == scenes.end()) it = scenes.emplace(std::pair{width, height}, make_bench_scene(width, height)).first;
  return it->second;
}

// What no warp can beat: read the reference's colour and δ once, write an eye image once.
void memory_floor(benchmark::State& state, const BenchScene& s) {
  WarpedImage out;
  out.reset(s.width, s.height);
  for (auto _ : state) {
    std::memcpy(out.colour.data(), s.left->colour().data(), s.left->colour().size());
    std::memcpy(out.delta.data(), s.left->delta().data(), s.left->delta().size() * sizeof(float));
    std::memset(out.holes.data(), 0, out.holes.size());
    benchmark::DoNotOptimize(out.colour.data());
    benchmark::ClobberMemory();
  }
}

void zbuffer_reference(benchmark::State& state, const BenchScene& s) {
  for (auto _ : state) {
    WarpedImage out = warp_reference_zbuffer(*s.left, s.left_eye);
    benchmark::DoNotOptimize(out.colour.data());
  }
}

void one_reference(benchmark::State& state, const BenchScene& s, Reconstruction method,
                   const detail::WarpKernels& kernels) {
  WarpOptions options;
  options.reconstruction = method;
  WarpedImage out;
  for (auto _ : state) {
    detail::warp_with(kernels, *s.left, s.left_eye, options, out);
    benchmark::DoNotOptimize(out.colour.data());
  }
}

// The warp engine's synthesis: facets from both references, composited by δ', residual
// holes filled. (synthesize_view's default also reads colour back from the references with
// a bicubic filter: `backward` measures that too.)
SynthesisOptions synthesis(bool backward) {
  SynthesisOptions options;
  options.fetch = backward ? ColourFetch::kBackwardBicubic : ColourFetch::kForwardWarp;
  return options;
}

// One eye from both references.
void two_references(benchmark::State& state, const BenchScene& s, bool backward) {
  const std::array<const Reference*, 2> refs{s.left.get(), s.right.get()};
  const SynthesisOptions options = synthesis(backward);
  WarpedImage out;
  SynthesisScratch scratch;
  for (auto _ : state) {
    synthesize_view(refs, s.left_eye, options, out, scratch);
    benchmark::DoNotOptimize(out.colour.data());
  }
}

// Both eyes of one viewer from both references, on `threads` threads.
void stereo_frame(benchmark::State& state, const BenchScene& s, int threads, bool backward) {
  const std::array<const Reference*, 2> refs{s.left.get(), s.right.get()};
  Receiver receiver(threads, synthesis(backward));
  receiver.set_references(refs);
  const std::array<View, 2> eyes{s.left_eye, s.right_eye};
  std::array<WarpedImage, 2> out;
  for (auto _ : state) {
    receiver.render(eyes, out);
    benchmark::DoNotOptimize(out[0].colour.data());
  }
}

struct Size {
  const char* label;
  int width, height;
};

void register_all() {
  for (const Size size : {Size{"1920x1080", 1920, 1080}, Size{"1248x482", 1248, 482}}) {
    const std::string p = std::string(size.label) + "/";
    const int w = size.width, h = size.height;
    const auto add = [&](const std::string& name, auto&& body) {
      benchmark::RegisterBenchmark((p + name).c_str(),
                                   [w, h, body](benchmark::State& st) { body(st, scene_of_size(w, h)); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    };
    add("memory_floor", memory_floor);
    add("zbuffer_reference", zbuffer_reference);
    const std::pair<const char*, Reconstruction> methods[] = {
        {"points", Reconstruction::kPoints}, {"splats", Reconstruction::kSplats},
        {"facets", Reconstruction::kFacets}};
    for (const auto& [name, method] : methods) {
      const Reconstruction m = method;
      add(std::string(name), [m](benchmark::State& st, const BenchScene& s) {
        one_reference(st, s, m, detail::active_warp_kernels());
      });
      add(std::string(name) + "_plain", [m](benchmark::State& st, const BenchScene& s) {
        one_reference(st, s, m, detail::plain_warp_kernels());
      });
    }
    for (bool backward : {false, true}) {
      const std::string fetch = backward ? "_backward_fetch" : "";
      add("two_references" + fetch, [backward](benchmark::State& st, const BenchScene& s) {
        two_references(st, s, backward);
      });
      for (int threads : {1, 2})
        add("stereo_frame" + fetch + "_threads_" + std::to_string(threads),
            [threads, backward](benchmark::State& st, const BenchScene& s) {
              stereo_frame(st, s, threads, backward);
            });
    }
  }
}

}  // namespace
}  // namespace stereocast::bench

int main(int argc, char** argv) {
  // Defaults first, so that the same flags given on the command line override them.
  std::vector<char*> args{argv[0]};
  std::string repetitions = "--benchmark_repetitions=5";
  std::string aggregates = "--benchmark_report_aggregates_only=true";
  args.push_back(repetitions.data());
  args.push_back(aggregates.data());
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  stereocast::bench::register_all();
  stereocast::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_table();
  benchmark::Shutdown();
  return 0;
}
