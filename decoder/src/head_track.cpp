#include "stereocast/head_track.h"

#include <array>
#include <cctype>
#include <cmath>
#include <numbers>
#include <optional>

#include "stereocast/input_file.h"
#include "track_fields.h"

namespace stereocast {
namespace {

using track_internal::parse_number;
using track_internal::split_fields;

// Column names, for messages (spec/track.md).
std::string column_name(TrackFormat format, std::size_t i) {
  static constexpr std::array<const char*, 8> kQuaternion = {"t",  "px", "py", "pz",
                                                             "qw", "qx", "qy", "qz"};
  static constexpr std::array<const char*, 6> kTrace = {"X", "Y", "Z", "Yaw", "Pitch", "Roll"};
  switch (format) {
    case TrackFormat::kMatrix:
      return i == 0 ? "t" : "m" + std::to_string((i - 1) / 4) + std::to_string((i - 1) % 4);
    case TrackFormat::kQuaternion:
      return kQuaternion[i];
    case TrackFormat::kPoseTrace:
      return kTrace[i];
  }
  return "?";
}

bool is_pose_trace_header(const std::vector<std::string_view>& fields) {
  static constexpr std::array<std::string_view, 6> kNames = {"x", "y", "z", "yaw", "pitch", "roll"};
  if (fields.size() != kNames.size()) return false;
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (fields[i].size() != kNames[i].size()) return false;
    for (std::size_t k = 0; k < kNames[i].size(); ++k)
      if (std::tolower(static_cast<unsigned char>(fields[i][k])) != kNames[i][k]) return false;
  }
  return true;
}

Mat3 rotation_x(double a) {
  return Mat3::from_rows({1, 0, 0}, {0, std::cos(a), -std::sin(a)}, {0, std::sin(a), std::cos(a)});
}
Mat3 rotation_y(double a) {
  return Mat3::from_rows({std::cos(a), 0, std::sin(a)}, {0, 1, 0}, {-std::sin(a), 0, std::cos(a)});
}
Mat3 rotation_z(double a) {
  return Mat3::from_rows({std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1});
}

// Trace axes (X forward, Y left, Z up) -> tracker axes (x right, y up, z backward).
const Mat3 kTraceToTracker = Mat3::from_rows({0, -1, 0}, {0, 0, 1}, {-1, 0, 0});

// Through pose_from_matrix, so that a trace's poses get the checks the other formats get
// (a position no head reaches is refused as such).
Result<Pose> pose_from_trace_row(const std::array<double, 6>& v, const TrackReadOptions& options) {
  constexpr double kDegree = std::numbers::pi / 180;
  const Mat3 R_trace =
      rotation_z(v[3] * kDegree) * rotation_y(-v[4] * kDegree) * rotation_x(v[5] * kDegree);
  const Mat3 R = kTraceToTracker * R_trace * kTraceToTracker.transposed();
  const Vec3 p = options.trace_origin + kTraceToTracker * Vec3{v[0], v[1], v[2]};
  return pose_from_matrix({R(0, 0), R(0, 1), R(0, 2), p.x, R(1, 0), R(1, 1), R(1, 2), p.y, R(2, 0),
                           R(2, 1), R(2, 2), p.z, 0, 0, 0, 1});
}

// One data line of a known format; `values` are its numbers.
Result<TrackSample> sample_from_values(TrackFormat format, const std::vector<double>& values,
                                       long row, const TrackReadOptions& options) {
  TrackSample sample;
  Result<Pose> pose = Status(ErrorCode::kParseError, "unknown format");
  switch (format) {
    case TrackFormat::kMatrix: {
      std::array<double, 16> m;
      for (int i = 0; i < 16; ++i) m[i] = values[i + 1];
      sample.t = values[0];
      pose = pose_from_matrix(m);
      break;
    }
    case TrackFormat::kQuaternion:
      sample.t = values[0];
      pose = pose_from_quaternion({values[1], values[2], values[3]}, values[4], values[5],
                                  values[6], values[7]);
      break;
    case TrackFormat::kPoseTrace:
      sample.t = double(row) / options.frame_rate;
      pose = pose_from_trace_row({values[0], values[1], values[2], values[3], values[4], values[5]},
                                 options);
      break;
  }
  if (!pose.ok()) return pose.status();
  sample.pose = *pose;
  return sample;
}

std::size_t columns_of(TrackFormat format) {
  switch (format) {
    case TrackFormat::kMatrix:
      return 17;
    case TrackFormat::kQuaternion:
      return 8;
    case TrackFormat::kPoseTrace:
      return 6;
  }
  return 0;
}

}  // namespace

Result<HeadTrack> parse_head_track(std::string_view text, const std::string& source,
                                   const TrackReadOptions& options) {
  if (!(options.frame_rate > 0) || !std::isfinite(options.frame_rate))
    return Status(ErrorCode::kInvalidArgument, "track frame rate must be positive");
  HeadTrack track;
  std::optional<TrackFormat> format;
  long line_number = 0, data_rows = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    const std::vector<std::string_view> fields = split_fields(line);
    if (fields.empty() || fields[0].front() == '#') continue;
    const auto fail = [&](const std::string& what) {
      return Status(ErrorCode::kParseError,
                    source + ":" + std::to_string(line_number) + ": " + what);
    };
    if (!format && is_pose_trace_header(fields)) {
      format = TrackFormat::kPoseTrace;
      continue;
    }
    std::vector<double> values;
    for (std::string_view f : fields) {
      bool out_of_range = false;
      const std::optional<double> v = parse_number(f, out_of_range);
      if (!v) {
        if (out_of_range) return fail("'" + std::string(f) + "' is beyond the range of a double");
        if (!format && data_rows == 0 && values.empty()) break;  // a header line: skip it
        return fail("'" + std::string(f) + "' is not a number");
      }
      values.push_back(*v);
    }
    if (values.empty()) continue;
    if (!format) {
      if (values.size() == 17)
        format = TrackFormat::kMatrix;
      else if (values.size() == 8)
        format = TrackFormat::kQuaternion;
      else
        return fail("expected 17 columns (t + 4x4 matrix) or 8 (t, position, quaternion), got " +
                    std::to_string(values.size()));
    }
    if (values.size() != columns_of(*format))
      return fail("expected " + std::to_string(columns_of(*format)) + " columns, got " +
                  std::to_string(values.size()));
    // from_chars reads "nan" and "inf"; no field of any format may be either.
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!std::isfinite(values[i]))
        return fail("column " + std::to_string(i + 1) + " (" + column_name(*format, i) + ") is '" +
                    std::string(fields[i]) + "': every field must be a finite number");
    Result<TrackSample> sample = sample_from_values(*format, values, data_rows, options);
    if (!sample.ok()) return fail(sample.status().message());
    if (!std::isfinite(sample->t)) return fail("time is not finite");
    if (!track.samples.empty() && sample->t < track.samples.back().t)
      return fail("time goes backwards");
    track.samples.push_back(*sample);
    ++data_rows;
  }
  if (track.samples.empty()) return Status(ErrorCode::kParseError, source + ": no samples");
  track.format = *format;
  return track;
}

Result<HeadTrack> read_head_track(const std::string& path, const TrackReadOptions& options) {
  STEREOCAST_ASSIGN_OR_RETURN(const std::string text,
                              read_text_file(path, "head track", kMaxTextFileBytes));
  return parse_head_track(text, path, options);
}

}  // namespace stereocast
