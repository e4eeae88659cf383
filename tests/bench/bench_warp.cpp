// Warp benchmarks (issue 6): the memory floor, the plain Z-buffer reference warp, every warp
// path in its fast and plain versions, two references composited with holes filled, and a
// whole stereo frame on 1 and 2 threads, at 1920x1080 and at the paper's 1248x482 per eye.
//
// Every figure is the median over repetitions (5 unless --benchmark_repetitions says
// otherwise); the table printed at the end sets each one beside the memory floor and the
// Z-buffer reference measured in the same run, so the ratios hold on a noisy machine.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "bench_report.h"
#include "bench_scene.h"
#include "stereocast/composite.h"
#include "stereocast/exposure.h"
#include "stereocast/pose_prediction.h"
#include "stereocast/process_memory.h"
#include "stereocast/receiver.h"
#include "warp_kernels.h"

namespace stereocast::bench {
namespace {

const BenchScene& scene_of_size(int width, int height) {
  static std::map<std::pair<int, int>, BenchScene> scenes;
  auto it = scenes.find({width, height});
  if (it == scenes.end())
    it = scenes.emplace(std::pair{width, height}, make_bench_scene(width, height)).first;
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
SynthesisOptions synthesis(bool backward, Reconstruction method = Reconstruction::kFacets,
                           bool blend = true) {
  SynthesisOptions options;
  options.fetch = backward ? ColourFetch::kBackwardBicubic : ColourFetch::kForwardWarp;
  options.warp.reconstruction = method;
  options.blend_references = blend;
  return options;
}

// The real-time configuration (real_time_synthesis): Jacobian splats, forward colours, the
// second reference only filling what the nearest could not see, with point samples.
SynthesisOptions real_time() { return real_time_synthesis(); }

// `options` with colours read back bilinearly.
SynthesisOptions bilinear(SynthesisOptions options) {
  options.fetch = ColourFetch::kBackwardBilinear;
  return options;
}

// One eye from both references.
void two_references(benchmark::State& state, const BenchScene& s, const SynthesisOptions& options) {
  const std::array<const Reference*, 2> refs{s.left.get(), s.right.get()};
  WarpedImage out;
  SynthesisScratch scratch;
  for (auto _ : state) {
    synthesize_view(refs, s.left_eye, options, out, scratch);
    benchmark::DoNotOptimize(out.colour.data());
  }
}

// Both eyes of one viewer from both references, on `threads` threads.
void stereo_frame(benchmark::State& state, const BenchScene& s, int threads,
                  const SynthesisOptions& options) {
  const std::array<const Reference*, 2> refs{s.left.get(), s.right.get()};
  Receiver receiver(threads, options);
  receiver.set_references(refs);
  const std::array<View, 2> eyes{s.left_eye, s.right_eye};
  std::array<WarpedImage, 2> out;
  for (auto _ : state) {
    receiver.render(eyes, out);
    benchmark::DoNotOptimize(out[0].colour.data());
  }
}

// `eye` shown at `zoom` times its size: the same camera with pixels 1/zoom as large (the
// pixel centres kept where they are), as when low-resolution references are shown on a
// 1080p display.
View magnified(const View& eye, int zoom) {
  const double z = zoom, shift = (z - 1) / 2;
  const Mat3 to_eye = Mat3::from_rows({1 / z, 0, -shift / z}, {0, 1 / z, -shift / z}, {0, 0, 1});
  return View::from_p(eye.C(), eye.P() * to_eye, zoom * eye.width(), zoom * eye.height()).value();
}

// A quarter-size reference (480x270) warped with facets into a 1920x1080 eye: every cell
// covers about sixteen pixels, none is settled by the cell stage.
void facets_magnified(benchmark::State& state, const detail::WarpKernels& kernels) {
  const BenchScene& s = scene_of_size(480, 270);
  const View eye = magnified(s.left_eye, 4);
  WarpOptions options;
  WarpedImage out;
  for (auto _ : state) {
    detail::warp_with(kernels, *s.left, eye, options, out);
    benchmark::DoNotOptimize(out.colour.data());
  }
}

// Both eyes at 1920x1080 from two 480x270 references, 2 threads.
void stereo_frame_magnified(benchmark::State& state, const SynthesisOptions& options) {
  const BenchScene& s = scene_of_size(480, 270);
  const std::array<const Reference*, 2> refs{s.left.get(), s.right.get()};
  Receiver receiver(2, options);
  receiver.set_references(refs);
  const std::array<View, 2> eyes{magnified(s.left_eye, 4), magnified(s.right_eye, 4)};
  std::array<WarpedImage, 2> out;
  for (auto _ : state) {
    receiver.render(eyes, out);
    benchmark::DoNotOptimize(out[0].colour.data());
  }
}

// What the receiver does between the references of every unit (prepare_references): fit the
// second reference's exposure to the first's.
void exposure_fit(benchmark::State& state, const BenchScene& s) {
  for (auto _ : state) {
    const ExposureCorrection c = fit_exposure(*s.left, *s.right);
    benchmark::DoNotOptimize(c);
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
      benchmark::RegisterBenchmark(
          (p + name).c_str(), [w, h, body](benchmark::State& st) { body(st, scene_of_size(w, h)); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    };
    add("memory_floor", memory_floor);
    add("zbuffer_reference", zbuffer_reference);
    add("exposure_fit", exposure_fit);
    const std::pair<const char*, Reconstruction> methods[] = {{"points", Reconstruction::kPoints},
                                                              {"splats", Reconstruction::kSplats},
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
    // The default of stereocast-dec and the Decoder (facets, colours read back bicubically,
    // references blended), the same with forward colours, splats blended with either fetch,
    // the real-time configuration, and three of them with colours read back bilinearly.
    const std::pair<std::string, SynthesisOptions> configurations[] = {
        {"_default", SynthesisOptions{}},
        {"_facets_forward", synthesis(false)},
        {"_splats_backward", synthesis(true, Reconstruction::kSplats)},
        {"_splats_forward", synthesis(false, Reconstruction::kSplats)},
        {"_real_time", real_time()},
        {"_facets_bilinear", bilinear(synthesis(true))},
        {"_splats_bilinear", bilinear(synthesis(true, Reconstruction::kSplats))},
        {"_real_time_bilinear", bilinear(real_time())}};
    for (const auto& [suffix, options] : configurations) {
      const SynthesisOptions o = options;
      add("two_references" + suffix,
          [o](benchmark::State& st, const BenchScene& s) { two_references(st, s, o); });
      for (int threads : {1, 2})
        add("stereo_frame" + suffix + "_threads_" + std::to_string(threads),
            [threads, o](benchmark::State& st, const BenchScene& s) {
              stereo_frame(st, s, threads, o);
            });
    }
  }
  const auto add_magnified = [](const std::string& name, auto&& body) {
    benchmark::RegisterBenchmark(("480x270_to_1920x1080/" + name).c_str(), body)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  };
  add_magnified("facets",
                [](benchmark::State& st) { facets_magnified(st, detail::active_warp_kernels()); });
  add_magnified("facets_plain",
                [](benchmark::State& st) { facets_magnified(st, detail::plain_warp_kernels()); });
  // The forward part at the references' density (4x coarser here: view_density.h), and
  // the same at full size (max_density_factor = 1), what every view cost before.
  SynthesisOptions full_size;
  full_size.max_density_factor = 1;
  SynthesisOptions real_time_full_size = real_time();
  real_time_full_size.max_density_factor = 1;
  const std::pair<std::string, SynthesisOptions> magnified_configurations[] = {
      {"default", SynthesisOptions{}},
      {"default_full_size", full_size},
      {"real_time", real_time()},
      {"real_time_full_size", real_time_full_size}};
  for (const auto& [name, options] : magnified_configurations) {
    const SynthesisOptions o = options;
    add_magnified("stereo_frame_" + name + "_threads_2",
                  [o](benchmark::State& st) { stereo_frame_magnified(st, o); });
  }
}

// ---- Receiver figures (issue 6): peak memory, memory per viewer, pose-to-frame time.

// The process's peak resident set (getrusage ru_maxrss), in KiB.
long peak_rss_kib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// Resets the peak to the current resident set (Linux >= 4.0: "5" to /proc/self/clear_refs),
// so that a ru_maxrss delta measures what was allocated since, not an earlier peak (the
// synthetic scene's rendering). False where the kernel refuses; the deltas are then bounds.
bool reset_peak_rss() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
  clear.flush();
  return bool(clear);
}

struct ReceiverFigures {
  bool measured = false;
  int threads = 1;
  bool peak_reset = false;
  double receiver_mib = 0;    // one Receiver, one viewer's stereo frames, forward fetch
  double per_viewer_mib = 0;  // each further viewer (its two eye images)
  double pose_to_frame_ms = 0;
  double pose_to_frame_max_ms = 0;
};

double mib(long kib) { return double(kib) / 1024.0; }

// Run in a child process forked before any benchmark, so that each receiver's figures start
// from the same state: the decoded references exist (the scene), nothing of the decoder does
// (not even the warp kernels' per-thread buffers).
ReceiverFigures measure_receiver_here(const BenchScene& s, int threads) {
  ReceiverFigures f;
  f.measured = true;
  f.threads = threads;
  const std::array<const Reference*, 2> refs{s.left.get(), s.right.get()};
  const SynthesisOptions options = real_time();
  f.peak_reset = reset_peak_rss();
  const long before = peak_rss_kib();
  Receiver receiver(threads, options);
  receiver.set_references(refs);
  const std::array<View, 2> eyes{s.left_eye, s.right_eye};
  std::vector<WarpedImage> out(2);
  for (int frame = 0; frame < 3; ++frame) receiver.render(eyes, out);
  const long one_viewer = peak_rss_kib();
  f.receiver_mib = mib(one_viewer - before);
  // Three more viewers (their own eye images; the scratch is the thread's, shared).
  constexpr int kViewers = 4;
  std::vector<View> many;
  for (int v = 0; v < kViewers; ++v) many.insert(many.end(), eyes.begin(), eyes.end());
  out.resize(many.size());
  for (int frame = 0; frame < 2; ++frame) receiver.render(many, out);
  f.per_viewer_mib = mib(peak_rss_kib() - one_viewer) / (kViewers - 1);

  // The receiver loop: a tracked head pose arrives (120 Hz samples of a head swaying
  // sideways and nodding), is predicted 30 ms ahead (constant velocity), its two eyes are
  // placed 0.84 scene units apart (bench_scene.h), and both eye images are rendered.
  std::vector<TrackSample> track;
  for (int i = 0; i < 64; ++i) {
    const double t = i / 120.0;
    TrackSample sample;
    sample.t = t;
    sample.pose.p = {0.5 + 0.05 * std::sin(2 * t), 0.04 + 0.02 * std::sin(3 * t), 0.1};
    track.push_back(sample);
  }
  out.resize(2);
  std::vector<double> times;
  for (int k = 8; k < static_cast<int>(track.size()); k += 3) {
    const auto start = std::chrono::steady_clock::now();
    const Pose pose = predict_pose({track.data(), std::size_t(k) + 1}, track[k].t + 0.030);
    const Vec3 half_ipd = pose.R * Vec3{0.42, 0, 0};
    const std::array<View, 2> tracked{
        View::pinhole(s.width, s.height, s.width, pose.p - half_ipd).value(),
        View::pinhole(s.width, s.height, s.width, pose.p + half_ipd).value()};
    receiver.render(tracked, out);
    times.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
  }
  std::sort(times.begin(), times.end());
  f.pose_to_frame_ms = times[times.size() / 2];
  f.pose_to_frame_max_ms = times.back();
  return f;
}

// measure_receiver_here() in a child process (the struct comes back through a pipe).
ReceiverFigures measure_receiver(const BenchScene& s, int threads) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t child = fork();
  if (child < 0) return {};
  if (child == 0) {
    close(fds[0]);
    const ReceiverFigures f = measure_receiver_here(s, threads);
    const bool written = write(fds[1], &f, sizeof f) == static_cast<ssize_t>(sizeof f);
    _exit(written ? 0 : 1);
  }
  close(fds[1]);
  ReceiverFigures f;
  const bool read_all = read(fds[0], &f, sizeof f) == static_cast<ssize_t>(sizeof f);
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  return read_all ? f : ReceiverFigures{};
}

void print_receiver_figures(const std::vector<ReceiverFigures>& figures,
                            const RatioReporter& reporter) {
  const double frame_1 = reporter.median_of("1920x1080/stereo_frame_real_time_threads_1");
  const double frame_2 = reporter.median_of("1920x1080/stereo_frame_real_time_threads_2");
  std::printf(
      "\n| receiver, 1920x1080 per eye, two references, real-time configuration | value |\n"
      "|---|---:|\n");
  for (const ReceiverFigures& f : figures) {
    if (!f.measured) continue;
    std::printf(
        "| %d thread(s): peak memory of one receiver (one viewer) beyond the decoded references "
        "(ru_maxrss delta%s) | %.1f MiB |\n",
        f.threads, f.peak_reset ? "" : ", peak not reset: lower bound", f.receiver_mib);
    std::printf("| %d thread(s): memory per further viewer | %.1f MiB |\n", f.threads,
                f.per_viewer_mib);
    std::printf(
        "| %d thread(s): pose-to-frame (pose in -> both eye images), median / max | %.1f / %.1f ms "
        "|\n",
        f.threads, f.pose_to_frame_ms, f.pose_to_frame_max_ms);
  }
  if (frame_1 > 0)
    std::printf(
        "| viewers per core at 60 Hz stereo (16.7 ms / stereo_frame_real_time_threads_1) | %.2f "
        "|\n",
        (1000.0 / 60.0) / frame_1);
  if (frame_2 > 0)
    std::printf(
        "| viewers per receiver on 2 threads at 60 Hz (16.7 ms / stereo_frame_real_time_threads_2) "
        "| %.2f |\n",
        (1000.0 / 60.0) / frame_2);
}

}  // namespace
}  // namespace stereocast::bench

int main(int argc, char** argv) {
  stereocast::keep_freed_memory();  // frame after frame: process_memory.h
  // Defaults first, so that the same flags given on the command line override them.
  std::vector<char*> args{argv[0]};
  std::string repetitions = "--benchmark_repetitions=5";
  std::string aggregates = "--benchmark_report_aggregates_only=true";
  args.push_back(repetitions.data());
  args.push_back(aggregates.data());
  // --receiver_figures=false skips the receiver figures (about two seconds, the 1080p scene).
  bool figures = true;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--receiver_figures=false")
      figures = false;
    else
      args.push_back(argv[i]);
  }
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  std::vector<stereocast::bench::ReceiverFigures> receiver_figures;
  if (figures)
    for (int threads : {1, 2})
      receiver_figures.push_back(stereocast::bench::measure_receiver(
          stereocast::bench::scene_of_size(1920, 1080), threads));
  stereocast::bench::register_all();
  stereocast::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_table();
  if (figures) stereocast::bench::print_receiver_figures(receiver_figures, reporter);
  benchmark::Shutdown();
  return 0;
}
