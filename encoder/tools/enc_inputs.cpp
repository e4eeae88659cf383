#include "enc_inputs.h"

#include <cstdio>
#include <filesystem>
#include <utility>

#include "stereocast/image_io.h"
#include "stereocast/rig_file.h"

namespace stereocast::enc_tool {

namespace {

bool is_pattern(const std::string& path) { return path.find('%') != std::string::npos; }

std::string format_number(const std::string& pattern, int number) {
  char buffer[4096];
  std::snprintf(buffer, sizeof buffer, pattern.c_str(), number);
  return buffer;
}

Status inconsistent(LoadFailure& failure, Status status) {
  failure = LoadFailure::kInconsistent;
  return status;
}

Result<std::optional<DeltaMap>> read_known(const InputSpec& spec, const KnownMapSource& source,
                                           const View& view, double baseline,
                                           const std::string& path, LoadFailure& failure) {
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
  if (!delta.ok()) {
    const ErrorCode code = delta.status().code();
    failure = (code == ErrorCode::kIoError || code == ErrorCode::kUnsupportedFormat)
                  ? LoadFailure::kUnreadable
                  : LoadFailure::kInconsistent;
    return Status(code, path + ": " + delta.status().message());
  }
  if (!delta->same_size(Plane<float>(view.width(), view.height())))
    return inconsistent(failure,
                        Status(ErrorCode::kSizeMismatch, path + " does not have its view's size"));
  return std::optional<DeltaMap>(std::move(delta).value());
}

Result<Image> read_frame_image(const std::string& path, LoadFailure& failure) {
  Result<Image> image = read_image(path);
  if (!image.ok()) failure = LoadFailure::kUnreadable;
  return image;
}

}  // namespace

int first_frame_number(const std::string& pattern) {
  if (!is_pattern(pattern)) return 0;
  return std::filesystem::exists(format_number(pattern, 0)) ? 0 : 1;
}

std::string frame_path(const std::string& pattern, int first_number, int index) {
  return is_pattern(pattern) ? format_number(pattern, first_number + index) : pattern;
}

std::vector<std::string> frame_paths(const std::string& pattern) {
  if (!is_pattern(pattern)) return {pattern};
  std::vector<std::string> paths;
  for (int n = first_frame_number(pattern); std::filesystem::exists(format_number(pattern, n)); ++n)
    paths.push_back(format_number(pattern, n));
  return paths;
}

Result<Cameras> load_cameras(const InputSpec& spec, int width, int height, bool pair,
                             LoadFailure& failure) {
  Cameras cameras{default_left_camera(width, height), std::nullopt, 1.0, false};
  if (pair) cameras.right = default_right_camera(width, height);
  if (spec.rig.empty()) return cameras;
  Result<std::vector<RigCamera>> rig = read_rig_file(spec.rig);
  if (!rig.ok()) {
    failure = rig.status().code() == ErrorCode::kIoError ? LoadFailure::kUnreadable
                                                         : LoadFailure::kInconsistent;
    return rig.status();
  }
  if (rig->size() < (pair ? 2u : 1u))
    return inconsistent(failure, Status(ErrorCode::kInvalidArgument,
                                        spec.rig + " has " + std::to_string(rig->size()) +
                                            " camera(s); the pair needs two"));
  cameras.from_rig = true;
  cameras.left = (*rig)[0];
  cameras.right.reset();
  if (pair) cameras.right = (*rig)[1];
  if (rig->size() >= 2) cameras.baseline = norm((*rig)[1].view.C() - (*rig)[0].view.C());
  return cameras;
}

Result<LoadedFrame> load_frame(const InputSpec& spec, const Cameras& cameras, int first_number,
                               int index, LoadFailure& failure) {
  const auto path_of = [&](const std::string& p) { return frame_path(p, first_number, index); };
  Result<Image> left = read_frame_image(path_of(spec.left), failure);
  if (!left.ok()) return left.status();
  LoadedFrame frame{ViewInput{cameras.left, std::move(left).value(), {}}, std::nullopt};
  auto known = read_known(spec, spec.known_left, cameras.left.view, cameras.baseline,
                          path_of(spec.known_left.path), failure);
  if (!known.ok()) return known.status();
  frame.left.known_delta = std::move(known).value();
  if (spec.right.empty()) return frame;
  Result<Image> right = read_frame_image(path_of(spec.right), failure);
  if (!right.ok()) return right.status();
  frame.right = ViewInput{*cameras.right, std::move(right).value(), {}};
  auto known_right = read_known(spec, spec.known_right, cameras.right->view, cameras.baseline,
                                path_of(spec.known_right.path), failure);
  if (!known_right.ok()) return known_right.status();
  frame.right->known_delta = std::move(known_right).value();
  return frame;
}

Status dump_deltas(const std::string& directory, const std::vector<ReferenceView>& views,
                   std::optional<int> frame) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error)
    return Status(ErrorCode::kIoError, "cannot create " + directory + ": " + error.message());
  for (const ReferenceView& view : views) {
    std::string name = view.name;
    if (frame) name += "_" + format_number("%06d", *frame);
    STEREOCAST_RETURN_IF_ERROR(
        write_delta((std::filesystem::path(directory) / (name + ".exr")).string(), view.delta));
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
