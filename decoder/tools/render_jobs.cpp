#include "render_jobs.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <mutex>
#include <thread>

#include "stereocast/composite.h"
#include "stereocast/image_io.h"
#include "stereocast/pose_prediction.h"

namespace stereocast::dec {
namespace {

std::string six_digits(std::uint64_t n) {
  char text[32];
  std::snprintf(text, sizeof text, "%06llu", static_cast<unsigned long long>(n));
  return text;
}

std::string in_dir(const std::string& dir, const std::string& file) {
  return (std::filesystem::path(dir) / file).string();
}

Image hole_picture(const Mask& holes) {
  Image out(holes.width(), holes.height(), 1);
  for (std::size_t i = 0; i < holes.size(); ++i) out.data()[i] = holes.data()[i] ? 255 : 0;
  return out;
}

// Shared bookkeeping of the workers; every job writes its own files, so the output does not
// depend on which worker ran it.
class SummaryCollector {
 public:
  void add_image(double seconds, double holes) {
    std::lock_guard lock(mutex_);
    ++summary_.images;
    summary_.seconds += seconds;
    summary_.hole_fraction += holes;
  }
  void add_failure(const Status& status) {
    std::lock_guard lock(mutex_);
    ++summary_.skipped;
    std::cerr << "stereocast-dec: " << status.to_string() << '\n';
    if (summary_.first_error.ok()) summary_.first_error = status;
  }
  RenderSummary take() {
    if (summary_.images > 0) summary_.hole_fraction /= double(summary_.images);
    return summary_;
  }

 private:
  std::mutex mutex_;
  RenderSummary summary_;
};

// Runs job(i, worker) for i in [0, count) on `threads` workers, each with its own scratch.
template <typename Job>
void run_jobs(long count, int threads, Job&& job) {
  const int workers = std::max(1, std::min<int>(threads, int(std::max(1L, count))));
  std::atomic<long> next{0};
  const auto work = [&](int worker) {
    for (long i = next++; i < count; i = next++) job(i, worker);
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (std::thread& t : pool) t.join();
}

struct WorkerScratch {
  WarpedImage image;
  SynthesisScratch synthesis;
};

// Synthesises `desired` from the unit's references into `scratch.image`; returns seconds.
// The unit's exposure corrections return the output to the exposure at the desired view.
double synthesize(const UnitReferences& unit, const View& desired, SynthesisOptions options,
                  WorkerScratch& scratch) {
  options.exposure = unit.exposure;
  std::vector<const Reference*> refs;
  for (const Reference& r : unit.references) refs.push_back(&r);
  const auto start = std::chrono::steady_clock::now();
  synthesize_view(refs, desired, options, scratch.image, scratch.synthesis);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Writes the colour (unless the layout combines the eyes) and the optional δ' and hole files
// under `stem`.
Status write_outputs(const RenderSettings& s, const std::string& stem, const WarpedImage& image,
                     bool with_colour = true) {
  if (with_colour)
    STEREOCAST_RETURN_IF_ERROR(write_image(in_dir(s.output_dir, stem + ".png"), image.colour));
  if (!s.delta_dir.empty())
    STEREOCAST_RETURN_IF_ERROR(write_delta(in_dir(s.delta_dir, stem + ".exr"), image.delta));
  if (!s.holes_dir.empty())
    STEREOCAST_RETURN_IF_ERROR(
        write_image(in_dir(s.holes_dir, stem + ".png"), hole_picture(image.holes)));
  return Status::Ok();
}

// A view in which no reference surface lands (a camera looking away from the scene, or from
// behind it) is reported rather than written as an image made wholly by hole filling.
Status sees_something(const WarpedImage& image, const std::string& what) {
  if (image.hole_fraction() < 1.0) return Status::Ok();
  return Status(ErrorCode::kInvalidArgument,
                what + " sees nothing of the scene (no reference pixel lands in it); not written");
}

void report_progress(long done, long total, bool verbose) {
  if (!verbose && total < 100) return;
  const long step = std::max(1L, total / 10);
  if (done % step == 0 || done == total)
    std::cerr << "stereocast-dec: " << done << "/" << total << " frames\n";
}

}  // namespace

RenderSummary render_cameras(const std::vector<UnitReferences>& units,
                             const std::vector<RigCamera>& cameras,
                             const RenderSettings& settings) {
  SummaryCollector summary;
  std::vector<WorkerScratch> scratch(std::max(1, settings.threads));
  const long count = long(units.size() * cameras.size());
  run_jobs(count, settings.threads, [&](long job, int worker) {
    const UnitReferences& unit = units[std::size_t(job) / cameras.size()];
    const RigCamera& camera = cameras[std::size_t(job) % cameras.size()];
    WorkerScratch& w = scratch[worker];
    const double seconds = synthesize(unit, camera.view, settings.synthesis, w);
    const std::size_t position = std::size_t(job) / cameras.size();
    if (const Status seen = sees_something(
            w.image, "camera '" + camera.name + "', unit " + std::to_string(position));
        !seen.ok())
      return summary.add_failure(seen);
    summary.add_image(seconds, w.image.hole_fraction());
    // Named by the unit's position in the stream, not its informative index, which two units
    // may share.
    const std::string stem =
        units.size() == 1 ? camera.name : camera.name + "_" + six_digits(position);
    const Status written = write_outputs(settings, stem, w.image);
    if (!written.ok()) summary.add_failure(written);
  });
  return summary.take();
}

RenderSummary render_track(const std::vector<UnitReferences>& units,
                           const std::vector<double>& unit_seconds, const Display& display,
                           const Placement& placement, const HeadTrack& track,
                           const RenderSettings& settings) {
  SummaryCollector summary;
  std::vector<WorkerScratch> scratch(std::max(1, settings.threads));
  std::vector<Image> left_eye(scratch.size());
  std::atomic<long> frames_done{0};
  const long count = long(track.samples.size());
  run_jobs(count, settings.threads, [&](long job, int worker) {
    const TrackSample& sample = track.samples[std::size_t(job)];
    // The latest unit not after the sample (unit times are non-decreasing in the stream).
    const auto later = std::upper_bound(unit_seconds.begin(), unit_seconds.end(), sample.t);
    const std::size_t u =
        later == unit_seconds.begin() ? 0 : std::size_t(later - unit_seconds.begin()) - 1;
    const Pose pose = settings.predict_s > 0
                          ? predict_pose({track.samples.data(), std::size_t(job) + 1},
                                         sample.t + settings.predict_s)
                          : sample.pose;
    const EyePair eyes = eyes_for_pose(display, pose);
    WorkerScratch& w = scratch[worker];
    const std::string frame = six_digits(std::uint64_t(job));
    for (const auto& [eye, side] : {std::pair{eyes.left, "left"}, std::pair{eyes.right, "right"}}) {
      const Result<View> eye_view = display.eye_view(eye);
      if (!eye_view.ok()) {
        summary.add_failure(Status(eye_view.status().code(),
                                   "track sample " + std::to_string(job) +
                                       " (t = " + std::to_string(sample.t) + " s), " + side +
                                       " eye: " + eye_view.status().message() + "; frame skipped"));
        return;
      }
      const double seconds =
          synthesize(units[u], placement.view_to_scene(*eye_view), settings.synthesis, w);
      if (const Status seen =
              sees_something(w.image, "track sample " + std::to_string(job) + ", " + side + " eye");
          !seen.ok())
        return summary.add_failure(seen);
      summary.add_image(seconds, w.image.hole_fraction());
      const bool separate = settings.layout == StereoLayout::kSeparate;
      Status written = write_outputs(settings, frame + "_" + side, w.image, separate);
      if (!separate && std::string_view(side) == "left") left_eye[worker] = w.image.colour;
      if (!separate && std::string_view(side) == "right" && written.ok())
        written = write_image(in_dir(settings.output_dir, frame + ".png"),
                              compose_stereo(left_eye[worker], w.image.colour, settings.layout));
      if (!written.ok()) summary.add_failure(written);
    }
    report_progress(++frames_done, count, settings.verbose);
  });
  return summary.take();
}

}  // namespace stereocast::dec
