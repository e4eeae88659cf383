#include "render_jobs.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include "stereocast/image_io.h"
#include "stereocast/pose_prediction.h"

namespace stereocast::dec {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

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

// Bookkeeping shared by the rendering loop and the writer thread.
class SummaryCollector {
 public:
  void add_frame(double seconds) {
    std::lock_guard lock(mutex_);
    ++summary_.frames;
    summary_.synthesis_seconds += seconds;
    summary_.worst_frame_seconds = std::max(summary_.worst_frame_seconds, seconds);
  }
  void add_image(double holes) {
    std::lock_guard lock(mutex_);
    ++summary_.images;
    summary_.hole_fraction += holes;
  }
  void add_failure(const Status& status) {
    std::lock_guard lock(mutex_);
    ++summary_.skipped;
    std::cerr << "stereocast-dec: " << status.to_string() << '\n';
    if (summary_.first_error.ok()) summary_.first_error = status;
  }
  RenderSummary take(double wall_seconds) {
    if (summary_.images > 0) summary_.hole_fraction /= double(summary_.images);
    summary_.wall_seconds = wall_seconds;
    return summary_;
  }

 private:
  std::mutex mutex_;
  RenderSummary summary_;
};

// Runs file-writing jobs on `workers` threads of their own, at most `capacity` queued (the
// renderer waits beyond that, so memory stays bounded when the disk is the slower part). Each
// job writes its own files, so the order they finish in does not matter. PNG compression of a
// 3840x1080 frame takes longer than synthesising it, so one writer would be the bottleneck.
class FileWriter {
 public:
  FileWriter(SummaryCollector& summary, std::size_t capacity, int workers)
      : summary_(summary), capacity_(capacity) {
    for (int w = 0; w < std::max(1, workers); ++w) threads_.emplace_back([this] { work(); });
  }
  ~FileWriter() {
    {
      std::lock_guard lock(mutex_);
      closing_ = true;
    }
    changed_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  void add(std::function<Status()> job) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return jobs_.size() < capacity_; });
    jobs_.push_back(std::move(job));
    changed_.notify_all();
  }

 private:
  void work() {
    while (true) {
      std::function<Status()> job;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return closing_ || !jobs_.empty(); });
        if (jobs_.empty()) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      changed_.notify_all();
      if (const Status written = job(); !written.ok()) summary_.add_failure(written);
    }
  }

  SummaryCollector& summary_;
  const std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::function<Status()>> jobs_;
  bool closing_ = false;
  std::vector<std::thread> threads_;  // last: started once the rest is built
};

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

bool report_stream_errors(Decoder& decoder, const std::string& input) {
  bool any = false;
  for (const StreamError& e : decoder.take_errors()) {
    std::cerr << "stereocast-dec: " << input << ": " << stream_error_name(e.id) << " at byte "
              << e.offset << ": " << e.message << " (skipped)\n";
    any = true;
  }
  return any;
}

RenderSummary render_cameras(Decoder& decoder, const std::vector<RigCamera>& cameras,
                             const RenderSettings& settings) {
  const auto start = Clock::now();
  SummaryCollector summary;
  bool damaged = false;
  {
    FileWriter writer(summary, 4 * std::max<std::size_t>(1, cameras.size()), decoder.threads());
    std::vector<View> desired;
    for (const RigCamera& c : cameras) desired.push_back(c.view);
    std::vector<WarpedImage> images(cameras.size());
    Result<bool> next = decoder.has_unit();
    while (next.ok() && *next) {
      damaged |= report_stream_errors(decoder, settings.input);
      const std::uint64_t position = decoder.unit_position();
      const auto frame_start = Clock::now();
      decoder.render(desired, images);
      summary.add_frame(seconds_since(frame_start));
      // A lone unit's images are named after the camera alone: look one unit ahead.
      next = decoder.next_unit();
      const bool single = position == 0 && next.ok() && !*next;
      for (std::size_t c = 0; c < cameras.size(); ++c) {
        const std::string& name = cameras[c].name;
        const Status seen =
            sees_something(images[c], "camera '" + name + "', unit " + std::to_string(position));
        if (!seen.ok()) {
          summary.add_failure(seen);
          continue;
        }
        summary.add_image(images[c].hole_fraction());
        const std::string stem = single ? name : name + "_" + six_digits(position);
        writer.add([&settings, stem, image = std::move(images[c])] {
          return write_outputs(settings, stem, image);
        });
        images[c] = WarpedImage{};
      }
    }
    damaged |= report_stream_errors(decoder, settings.input);
    if (!next.ok()) summary.add_failure(next.status());
  }
  RenderSummary result = summary.take(seconds_since(start));
  result.damaged = damaged;
  return result;
}

RenderSummary render_track(Decoder& decoder, const HeadTrack& track,
                           const RenderSettings& settings) {
  const auto start = Clock::now();
  SummaryCollector summary;
  bool damaged = false;
  {
    FileWriter writer(summary, 4, decoder.threads());
    const long count = long(track.samples.size());
    std::vector<StereoFrame> frame(1);
    for (long job = 0; job < count; ++job) {
      const TrackSample& sample = track.samples[std::size_t(job)];
      const Result<bool> unit = decoder.advance_to(sample.t);
      damaged |= report_stream_errors(decoder, settings.input);
      if (!unit.ok() || !*unit) {
        summary.add_failure(
            unit.ok() ? Status(ErrorCode::kCorruptStream, "no access unit could be decoded")
                      : unit.status());
        break;
      }
      const Pose pose = settings.predict_s > 0
                            ? predict_pose({track.samples.data(), std::size_t(job) + 1},
                                           sample.t + settings.predict_s)
                            : sample.pose;
      const auto frame_start = Clock::now();
      const std::vector<Status> rendered = decoder.render_eyes({&pose, 1}, frame);
      const std::string what =
          "track sample " + std::to_string(job) + " (t = " + std::to_string(sample.t) + " s)";
      if (!rendered[0].ok()) {
        summary.add_failure(
            Status(rendered[0].code(), what + ": " + rendered[0].message() + "; frame skipped"));
        continue;
      }
      summary.add_frame(seconds_since(frame_start));
      StereoFrame& f = frame[0];
      Status seen = sees_something(f.left, what + ", left eye");
      if (seen.ok()) seen = sees_something(f.right, what + ", right eye");
      if (!seen.ok()) {
        summary.add_failure(seen);
        continue;
      }
      summary.add_image(f.left.hole_fraction());
      summary.add_image(f.right.hole_fraction());
      writer.add([&settings, name = six_digits(std::uint64_t(job)), eyes = std::move(f)] {
        const bool separate = settings.layout == StereoLayout::kSeparate;
        STEREOCAST_RETURN_IF_ERROR(write_outputs(settings, name + "_left", eyes.left, separate));
        STEREOCAST_RETURN_IF_ERROR(write_outputs(settings, name + "_right", eyes.right, separate));
        if (separate) return Status::Ok();
        return write_image(in_dir(settings.output_dir, name + ".png"),
                           compose_stereo(eyes.left.colour, eyes.right.colour, settings.layout));
      });
      frame[0] = StereoFrame{};
      report_progress(job + 1, count, settings.verbose);
    }
  }
  RenderSummary result = summary.take(seconds_since(start));
  result.damaged = damaged;
  return result;
}

}  // namespace stereocast::dec
