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

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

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
    // Below the synthesis threads: writing is what may wait (the queue holds the frames), and
    // the frame times -v reports are then the synthesis's own, not a share of the cores.
    // Linux gives each thread its own nice value; elsewhere this may lower the whole process.
#ifdef __linux__
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
#endif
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

// Images the writers are done with, for the next ones to be rendered into: a fresh 1080p eye
// image (colour, δ', holes: 16 MB) costs its first-touch page faults, which on a virtual
// machine took longer than synthesising it (about 40 ms). Declared before the FileWriter, so
// it outlives the writers' threads.
template <typename T>
class Recycler {
 public:
  T take() {
    std::lock_guard lock(mutex_);
    if (free_.empty()) return T{};
    T item = std::move(free_.back());
    free_.pop_back();
    return item;
  }
  void give(T item) {
    std::lock_guard lock(mutex_);
    free_.push_back(std::move(item));
  }

 private:
  std::mutex mutex_;
  std::vector<T> free_;
};

// Frames are written one after another, beside the synthesis: fast PNG compression.
constexpr ImageWriteOptions kFrameWriting{.fast = true};

// Writes the colour (unless the layout combines the eyes) and the optional δ' and hole files
// under `stem`.
Status write_outputs(const RenderSettings& s, const std::string& stem, const WarpedImage& image,
                     bool with_colour = true) {
  if (with_colour)
    STEREOCAST_RETURN_IF_ERROR(
        write_image(in_dir(s.output_dir, stem + ".png"), image.colour, kFrameWriting));
  if (!s.delta_dir.empty())
    STEREOCAST_RETURN_IF_ERROR(write_delta(in_dir(s.delta_dir, stem + ".exr"), image.delta));
  if (!s.holes_dir.empty())
    STEREOCAST_RETURN_IF_ERROR(
        write_image(in_dir(s.holes_dir, stem + ".png"), hole_picture(image.holes), kFrameWriting));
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
    Recycler<WarpedImage> recycled;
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
      if (settings.on_unit) settings.on_unit(decoder);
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
        writer.add([&settings, &recycled, stem, image = std::move(images[c])]() mutable {
          const Status written = write_outputs(settings, stem, image);
          recycled.give(std::move(image));
          return written;
        });
        images[c] = recycled.take();
      }
    }
    damaged |= report_stream_errors(decoder, settings.input);
    if (!next.ok()) summary.add_failure(next.status());
  }
  RenderSummary result = summary.take(seconds_since(start));
  result.damaged = damaged;
  return result;
}

namespace {

// Looking Glass software recognises a quilt by its file name: "_qs<C>x<R>a<aspect>", the
// aspect of one view (width / height).
std::string quilt_file_suffix(const Display& display, const QuiltLayout& layout) {
  char text[64];
  std::snprintf(text, sizeof text, "_qs%dx%da%.4g", layout.columns, layout.rows,
                double(display.screen().width_px) / display.screen().height_px);
  return text;
}

// One stereo frame per sample: `count` samples at times `time_of(i)`, each rendered by
// `render(i, frame)` from the unit the sample sees (an error skips the sample).
template <typename TimeOf, typename RenderFrame>
RenderSummary render_stereo_samples(Decoder& decoder, long count, TimeOf time_of,
                                    RenderFrame render, const RenderSettings& settings) {
  const auto start = Clock::now();
  SummaryCollector summary;
  bool damaged = false;
  {
    Recycler<StereoFrame> recycled;
    FileWriter writer(summary, 4, decoder.threads());
    StereoFrame frame;
    for (long job = 0; job < count; ++job) {
      const double t = time_of(job);
      const Result<bool> unit = decoder.advance_to(t);
      damaged |= report_stream_errors(decoder, settings.input);
      if (!unit.ok() || !*unit) {
        summary.add_failure(
            unit.ok() ? Status(ErrorCode::kCorruptStream, "no access unit could be decoded")
                      : unit.status());
        break;
      }
      const auto frame_start = Clock::now();
      const Status rendered = render(job, frame);
      const std::string what =
          "track sample " + std::to_string(job) + " (t = " + std::to_string(t) + " s)";
      if (!rendered.ok()) {
        summary.add_failure(
            Status(rendered.code(), what + ": " + rendered.message() + "; frame skipped"));
        continue;
      }
      summary.add_frame(seconds_since(frame_start));
      Status seen = sees_something(frame.left, what + ", left eye");
      if (seen.ok()) seen = sees_something(frame.right, what + ", right eye");
      if (!seen.ok()) {
        summary.add_failure(seen);
        continue;
      }
      summary.add_image(frame.left.hole_fraction());
      summary.add_image(frame.right.hole_fraction());
      writer.add([&settings, &recycled, name = six_digits(std::uint64_t(job)),
                  eyes = std::move(frame)]() mutable {
        const auto write = [&]() -> Status {
          const bool separate = settings.layout == StereoLayout::kSeparate;
          STEREOCAST_RETURN_IF_ERROR(write_outputs(settings, name + "_left", eyes.left, separate));
          STEREOCAST_RETURN_IF_ERROR(
              write_outputs(settings, name + "_right", eyes.right, separate));
          if (separate) return Status::Ok();
          return write_image(in_dir(settings.output_dir, name + ".png"),
                             compose_stereo(eyes.left.colour, eyes.right.colour, settings.layout),
                             kFrameWriting);
        };
        const Status written = write();
        recycled.give(std::move(eyes));
        return written;
      });
      frame = recycled.take();
      report_progress(job + 1, count, settings.verbose);
    }
  }
  RenderSummary result = summary.take(seconds_since(start));
  result.damaged = damaged;
  return result;
}

// The quilt of the current unit, a row of tiles at a time (at most one row of views exists
// besides the quilt).
Result<WarpedImage> render_quilt(Decoder& decoder, const Display& display,
                                 const QuiltLayout& layout, const Placement& placement,
                                 const std::vector<Vec3>& eyes) {
  const int tile_w = display.screen().width_px, tile_h = display.screen().height_px;
  WarpedImage quilt;
  quilt.colour = Image(layout.columns * tile_w, layout.rows * tile_h, 3);
  quilt.delta = DeltaMap(quilt.colour.width(), quilt.colour.height());
  quilt.holes = Mask(quilt.colour.width(), quilt.colour.height());
  for (int row = 0; row < layout.rows; ++row) {
    std::vector<View> views;
    for (int c = 0; c < layout.columns; ++c) {
      STEREOCAST_ASSIGN_OR_RETURN(const View eye,
                                  display.eye_view(eyes[std::size_t(row * layout.columns + c)]));
      views.push_back(placement.view_to_scene(eye));
    }
    std::vector<WarpedImage> tiles(views.size());
    decoder.render(views, tiles);
    for (int c = 0; c < layout.columns; ++c) {
      const int view = row * layout.columns + c;
      paste_tile(tiles[std::size_t(c)].colour, layout, view, quilt.colour);
      paste_tile(tiles[std::size_t(c)].delta, layout, view, quilt.delta);
      paste_tile(tiles[std::size_t(c)].holes, layout, view, quilt.holes);
    }
  }
  return quilt;
}

}  // namespace

RenderSummary render_track(Decoder& decoder, const HeadTrack& track,
                           const RenderSettings& settings) {
  const auto time_of = [&](long i) { return track.samples[std::size_t(i)].t; };
  const auto render = [&](long i, StereoFrame& frame) {
    const Pose pose = settings.predict_s > 0
                          ? predict_pose({track.samples.data(), std::size_t(i) + 1},
                                         track.samples[std::size_t(i)].t + settings.predict_s)
                          : track.samples[std::size_t(i)].pose;
    return decoder.render_eyes({&pose, 1}, {&frame, 1})[0];
  };
  return render_stereo_samples(decoder, long(track.samples.size()), time_of, render, settings);
}

RenderSummary render_hmd_track(Decoder& decoder, const HmdTrack& track, const Display& display,
                               const RenderSettings& settings) {
  const auto time_of = [&](long i) { return track.samples[std::size_t(i)].t; };
  const auto render = [&](long i, StereoFrame& frame) -> Status {
    const HmdSample& sample = track.samples[std::size_t(i)];
    STEREOCAST_ASSIGN_OR_RETURN(const Placement placement, decoder.placement());
    const int w = display.screen().width_px, h = display.screen().height_px;
    STEREOCAST_ASSIGN_OR_RETURN(const View left, hmd_eye_view(sample.left, w, h));
    STEREOCAST_ASSIGN_OR_RETURN(const View right, hmd_eye_view(sample.right, w, h));
    const View views[] = {placement.view_to_scene(left), placement.view_to_scene(right)};
    WarpedImage images[2];
    decoder.render(views, images);
    frame.left = std::move(images[0]);
    frame.right = std::move(images[1]);
    return Status::Ok();
  };
  return render_stereo_samples(decoder, long(track.samples.size()), time_of, render, settings);
}

RenderSummary render_quilts(Decoder& decoder, const Display& display, const QuiltLayout& layout,
                            const RenderSettings& settings) {
  const auto start = Clock::now();
  SummaryCollector summary;
  bool damaged = false;
  {
    FileWriter writer(summary, 2, decoder.threads());
    const std::vector<Vec3> eyes = quilt_eyes(display, layout);
    const std::string suffix = quilt_file_suffix(display, layout);
    Result<bool> next = decoder.has_unit();
    while (next.ok() && *next) {
      damaged |= report_stream_errors(decoder, settings.input);
      const std::uint64_t position = decoder.unit_position();
      const Result<Placement> placement = decoder.placement();
      if (!placement.ok()) {
        summary.add_failure(placement.status());
        break;
      }
      const auto frame_start = Clock::now();
      Result<WarpedImage> quilt = render_quilt(decoder, display, layout, *placement, eyes);
      summary.add_frame(seconds_since(frame_start));
      next = decoder.next_unit();
      const std::string what = "quilt of unit " + std::to_string(position);
      const Status seen = quilt.ok() ? sees_something(*quilt, what) : quilt.status();
      if (!seen.ok()) {
        summary.add_failure(seen);
        continue;
      }
      summary.add_image(quilt->hole_fraction());
      writer.add([&settings, stem = six_digits(position) + suffix, image = std::move(*quilt)] {
        return write_outputs(settings, stem, image);
      });
    }
    damaged |= report_stream_errors(decoder, settings.input);
    if (!next.ok()) summary.add_failure(next.status());
  }
  RenderSummary result = summary.take(seconds_since(start));
  result.damaged = damaged;
  return result;
}

}  // namespace stereocast::dec
