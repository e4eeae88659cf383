// The files of a synthetic sequence, frame by frame.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "stereocast/frame_pattern.h"
#include "stereocast/image_io.h"
#include "stereocast/limits.h"
#include "stereocast/synth_sequence_files.h"

namespace stereocast::synth {
namespace {

Status check(const SequenceFiles& files) {
  if (files.frames < 1 || files.frames > kMaxSequenceFrames)
    return Status(ErrorCode::kInvalidArgument, "frames must be 1.." +
                                                   std::to_string(kMaxSequenceFrames) + ", got " +
                                                   std::to_string(files.frames));
  if (!limits::side_ok(files.width, files.height))
    return Status(ErrorCode::kInvalidArgument,
                  "frame size " + std::to_string(files.width) + "x" + std::to_string(files.height) +
                      " is outside 1.." + std::to_string(limits::kMaxSide) + " a side");
  if (!(files.fps >= 1e-3 && files.fps <= 1e6))
    return Status(ErrorCode::kInvalidArgument,
                  "fps must be in [0.001, 1e6], got " + std::to_string(files.fps));
  return Status::Ok();
}

Status make_directory(const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error)
    return Status(ErrorCode::kIoError,
                  "cannot create directory '" + dir.string() + "': " + error.message());
  return Status::Ok();
}

// `name` followed by the frame number, zero-padded to 4 digits (wider past 9999).
std::string numbered(const std::filesystem::path& dir, const std::string& name, std::int64_t frame,
                     const std::string& extension) {
  // Names are fixed here or camera names (letters, digits, '-', '_'): never a '%'.
  const Result<FramePattern> pattern = FramePattern::parse(name + "_%04d" + extension);
  return (dir / pattern->path(frame)).string();
}

Status write_timestamps(const std::string& path, std::int64_t frames, double fps) {
  std::ofstream out(path, std::ios::binary);
  out << "frame,timestamp_ns\n";
  for (std::int64_t f = 0; f < frames; ++f) out << f << ',' << timestamp_ns(f, fps) << '\n';
  out.close();
  if (!out) return Status(ErrorCode::kIoError, path + ": cannot write");
  return Status::Ok();
}

}  // namespace

std::int64_t timestamp_ns(std::int64_t frame, double fps) {
  return std::llround(static_cast<double>(frame) * 1e9 / fps);
}

Status write_sequence(const Sequence& sequence, const SequenceFiles& files,
                      const std::function<void(std::int64_t frame)>& progress) {
  STEREOCAST_RETURN_IF_ERROR(check(files));
  const std::filesystem::path dir(files.dir);
  STEREOCAST_RETURN_IF_ERROR(make_directory(dir));
  if (!files.truth.empty()) STEREOCAST_RETURN_IF_ERROR(make_directory(dir / "truth"));
  for (std::int64_t frame = 0; frame < files.frames; ++frame) {
    const Scene scene = scene_at(sequence, frame);
    STEREOCAST_ASSIGN_OR_RETURN(const std::vector<RigCamera> rig,
                                rig_at(sequence, frame, files.width, files.height));
    for (const RigCamera& camera : rig) {
      const Rendering rendering = render(scene, camera.view);
      STEREOCAST_RETURN_IF_ERROR(
          write_image(numbered(dir, camera.name, frame, ".png"), rendering.colour));
      STEREOCAST_RETURN_IF_ERROR(
          write_delta(numbered(dir, camera.name + "_delta", frame, ".exr"), rendering.delta));
    }
    if (frame == 0) STEREOCAST_RETURN_IF_ERROR(write_rig_file((dir / "rig.json").string(), rig));
    if (sequence.rig_motion)
      STEREOCAST_RETURN_IF_ERROR(write_rig_file(numbered(dir, "rig", frame, ".json"), rig));
    for (const RigCamera& camera : files.truth)
      STEREOCAST_RETURN_IF_ERROR(write_image(numbered(dir / "truth", camera.name, frame, ".png"),
                                             render(scene, camera.view).colour));
    if (progress) progress(frame);
  }
  return write_timestamps((dir / "timestamps.csv").string(), files.frames, files.fps);
}

}  // namespace stereocast::synth
