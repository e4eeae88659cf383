#include "enc_inputs.h"

#include <cstdio>
#include <filesystem>
#include <utility>

#include "stereocast/image_io.h"
#include "stereocast/rig_file.h"

namespace stereocast::enc_tool {

namespace {

Result<std::optional<FramePattern>> parse_optional(const char* flag, const std::string& text) {
  if (text.empty()) return std::optional<FramePattern>();
  Result<FramePattern> pattern = FramePattern::parse(text);
  if (!pattern.ok())
    return Status(ErrorCode::kInvalidArgument,
                  std::string(flag) + ": " + pattern.status().message());
  return std::optional<FramePattern>(std::move(pattern).value());
}

// True when `path` names an existing file; errors other than "not found" (a name too long,
// a folder without permission) are reported rather than read as "the sequence ends here".
Result<bool> exists(const std::string& path) {
  std::error_code error;
  const bool found = std::filesystem::exists(path, error);
  if (error && error != std::errc::no_such_file_or_directory)
    return Status(ErrorCode::kIoError, path + ": " + error.message());
  return found;
}

Result<std::optional<DeltaMap>> read_known(const InputSpec& spec, const KnownMapSource& source,
                                           const View& view, double baseline,
                                           const std::string& path) {
  using Kind = KnownMapSource::Kind;
  if (source.kind == Kind::kNone) return std::optional<DeltaMap>();
  Result<DeltaMap> delta = Status(ErrorCode::kInvalidArgument, "unreachable");
  if (source.kind == Kind::kDelta) {
    delta = read_delta(path);
  } else {
    Result<Plane<float>> raw = read_scalar_map(path);
    if (!raw.ok())
      delta = raw.status();
    else if (source.kind == Kind::kDepth)
      delta = delta_from_depth_map(view, *raw);
    else
      delta = delta_from_disparity_map(view, *raw, baseline, spec.disparity_scale,
                                       spec.disparity_unknown);
  }
  if (!delta.ok()) return Status(delta.status().code(), path + ": " + delta.status().message());
  if (delta->width() != view.width() || delta->height() != view.height())
    return Status(ErrorCode::kSizeMismatch, path + " does not have its view's size");
  return std::optional<DeltaMap>(std::move(delta).value());
}

}  // namespace

Result<FrameSources> find_frames(const InputSpec& spec) {
  FrameSources sources;
  STEREOCAST_ASSIGN_OR_RETURN(const auto left, parse_optional("--left", spec.left));
  if (!left) return Status(ErrorCode::kInvalidArgument, "--left: give an image or a pattern");
  sources.left = *left;
  STEREOCAST_ASSIGN_OR_RETURN(sources.right, parse_optional("--right", spec.right));
  STEREOCAST_ASSIGN_OR_RETURN(sources.known_left,
                              parse_optional("the left map", spec.known_left.path));
  STEREOCAST_ASSIGN_OR_RETURN(sources.known_right,
                              parse_optional("the right map", spec.known_right.path));
  sources.sequence = sources.left.numbered();
  if (!sources.sequence) {
    sources.left_frames = {sources.left.path(0)};
    return sources;
  }
  STEREOCAST_ASSIGN_OR_RETURN(const bool zero, exists(sources.left.path(0)));
  sources.first_number = zero ? 0 : 1;
  for (std::int64_t n = sources.first_number;; ++n) {
    const std::string path = sources.left.path(n);
    STEREOCAST_ASSIGN_OR_RETURN(const bool found, exists(path));
    if (!found) break;
    sources.left_frames.push_back(path);
  }
  if (sources.left_frames.empty())
    return Status(ErrorCode::kIoError, "no frame matches " + spec.left + " (tried " +
                                           sources.left.path(0) + " and " + sources.left.path(1) +
                                           ")");
  return sources;
}

Result<Cameras> load_cameras(const InputSpec& spec, int width, int height, bool pair) {
  if (spec.rig.empty()) {
    Cameras cameras{default_left_camera(width, height), std::nullopt, 1.0, false};
    if (pair) cameras.right = default_right_camera(width, height);
    return cameras;
  }
  STEREOCAST_ASSIGN_OR_RETURN(const std::vector<RigCamera> rig, read_rig_file(spec.rig));
  if (rig.size() < (pair ? 2u : 1u))
    return Status(ErrorCode::kInvalidArgument, spec.rig + " has " + std::to_string(rig.size()) +
                                                   " camera(s); the pair needs two");
  Cameras cameras{rig[0], std::nullopt, 1.0, true};
  if (pair) cameras.right = rig[1];
  if (rig.size() >= 2) cameras.baseline = norm(rig[1].view.C() - rig[0].view.C());
  // A pair needs a baseline: δ's quantisation and every disparity are relative to it.
  if (pair && !(cameras.baseline > 0))
    return Status(ErrorCode::kInvalidArgument,
                  spec.rig + ": cameras '" + rig[0].name + "' and '" + rig[1].name +
                      "' have the same centre: a stereo pair needs a baseline (spec/rig.md)");
  return cameras;
}

Result<LoadedFrame> load_frame(const InputSpec& spec, const FrameSources& sources,
                               const Cameras& cameras, int index) {
  const std::int64_t number = sources.first_number + index;
  const auto path_of = [&](const std::optional<FramePattern>& p) {
    return p ? p->path(number) : std::string();
  };
  STEREOCAST_ASSIGN_OR_RETURN(Image left, read_image(sources.left.path(number)));
  LoadedFrame frame{ViewInput{cameras.left, std::move(left), {}}, std::nullopt};
  STEREOCAST_ASSIGN_OR_RETURN(frame.left.known_delta,
                              read_known(spec, spec.known_left, cameras.left.view, cameras.baseline,
                                         path_of(sources.known_left)));
  if (!sources.right) return frame;
  STEREOCAST_ASSIGN_OR_RETURN(Image right, read_image(path_of(sources.right)));
  frame.right = ViewInput{*cameras.right, std::move(right), {}};
  STEREOCAST_ASSIGN_OR_RETURN(frame.right->known_delta,
                              read_known(spec, spec.known_right, cameras.right->view,
                                         cameras.baseline, path_of(sources.known_right)));
  return frame;
}

Status dump_deltas(const std::string& directory, const std::vector<ReferenceView>& views,
                   std::optional<int> frame, const std::vector<std::string>& inputs) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error)
    return Status(ErrorCode::kIoError, "cannot create " + directory + ": " + error.message());
  for (const ReferenceView& view : views) {
    std::string name = view.name;
    if (frame) {
      char digits[16];
      std::snprintf(digits, sizeof digits, "_%06d", *frame);
      name += digits;
    }
    const std::string path = (std::filesystem::path(directory) / (name + ".exr")).string();
    for (const std::string& input : inputs) {
      std::error_code e;
      if (std::filesystem::exists(path, e) && std::filesystem::equivalent(path, input, e))
        return Status(ErrorCode::kInvalidArgument,
                      "--dump-delta would overwrite the input " + input);
    }
    STEREOCAST_RETURN_IF_ERROR(write_delta(path, view.delta));
  }
  return Status::Ok();
}

void append_matches(std::string& csv, int frame, const MatchReport& report) {
  char line[160];
  for (const SparseCorrespondence& c : report.inlier_pairs) {
    std::snprintf(line, sizeof line, "%d,%.3f,%.3f,%.3f,%.3f\n", frame, double(c.x), double(c.y),
                  double(c.other_x), double(c.other_y));
    csv += line;
  }
}

}  // namespace stereocast::enc_tool
