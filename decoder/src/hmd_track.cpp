#include "stereocast/hmd_track.h"

#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "stereocast/display.h"
#include "stereocast/input_file.h"
#include "track_fields.h"

namespace stereocast {
namespace {

using track_internal::parse_number;
using track_internal::split_fields;

constexpr std::array<const char*, 13> kColumns = {
    "t",  "eye", "px",         "py",          "pz",       "qx",        "qy",
    "qz", "qw",  "angle_left", "angle_right", "angle_up", "angle_down"};

std::string number_text(double v) { return std::to_string(v); }

Status check_fov(const EyeFov& f) {
  const double limit = std::numbers::pi / 2;
  const std::array<double, 4> angles = {f.angle_left, f.angle_right, f.angle_up, f.angle_down};
  for (std::size_t i = 0; i < angles.size(); ++i)
    if (!(std::abs(angles[i]) < limit))
      return Status(ErrorCode::kInvalidArgument,
                    std::string(kColumns[9 + i]) + " is " + number_text(angles[i]) +
                        " rad: a half-angle must lie within (-pi/2, pi/2)");
  if (!(f.angle_left < f.angle_right))
    return Status(ErrorCode::kInvalidArgument, "angle_left (" + number_text(f.angle_left) +
                                                   ") must be less than angle_right (" +
                                                   number_text(f.angle_right) + ")");
  if (!(f.angle_down < f.angle_up))
    return Status(ErrorCode::kInvalidArgument, "angle_down (" + number_text(f.angle_down) +
                                                   ") must be less than angle_up (" +
                                                   number_text(f.angle_up) + ")");
  return Status::Ok();
}

// One eye line's numbers (every column but the eye's name) as an eye.
Result<HmdEye> eye_from_values(const std::array<double, 13>& v) {
  // OpenXR's x, y, z, w; pose_from_quaternion takes w first.
  STEREOCAST_ASSIGN_OR_RETURN(const Pose pose,
                              pose_from_quaternion({v[2], v[3], v[4]}, v[8], v[5], v[6], v[7]));
  HmdEye eye{pose.p, pose.R, {v[9], v[10], v[11], v[12]}};
  STEREOCAST_RETURN_IF_ERROR(check_fov(eye.fov));
  return eye;
}

// A time whose lines are being collected.
struct PendingSample {
  HmdSample sample;
  bool has_left = false, has_right = false;
  long line = 0;  // of its first eye
};

}  // namespace

bool is_hmd_track(std::string_view text) {
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::vector<std::string_view> fields = split_fields(text.substr(pos, end - pos));
    pos = end + 1;
    if (fields.empty() || fields[0].front() == '#') continue;
    if (fields.size() >= 2 && (fields[1] == "left" || fields[1] == "right")) return true;
    bool out_of_range = false;
    if (parse_number(fields[0], out_of_range) || out_of_range) return false;  // a data line
  }
  return false;
}

Result<HmdTrack> parse_hmd_track(std::string_view text, const std::string& source) {
  HmdTrack track;
  std::optional<PendingSample> pending;
  long line_number = 0;
  const auto at = [&](long line, const std::string& what) {
    return Status(ErrorCode::kParseError, source + ":" + std::to_string(line) + ": " + what);
  };
  const auto missing_eye = [&](const PendingSample& p) {
    return at(p.line, "t = " + number_text(p.sample.t) + " s has a " +
                          (p.has_left ? "left" : "right") + " eye but no " +
                          (p.has_left ? "right" : "left") +
                          " eye: each time needs one line per eye");
  };
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::vector<std::string_view> fields = split_fields(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_number;
    if (fields.empty() || fields[0].front() == '#') continue;
    bool out_of_range = false;
    if (!pending && track.samples.empty() && !parse_number(fields[0], out_of_range) &&
        !out_of_range)
      continue;  // a header line
    if (fields.size() != kColumns.size())
      return at(line_number,
                "expected 13 columns (t, eye, px, py, pz, qx, qy, qz, qw, "
                "angle_left, angle_right, angle_up, angle_down), got " +
                    std::to_string(fields.size()));
    if (fields[1] != "left" && fields[1] != "right")
      return at(line_number,
                "column 2 (eye) is '" + std::string(fields[1]) + "': expected left or right");
    std::array<double, 13> values{};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i == 1) continue;
      const std::optional<double> v = parse_number(fields[i], out_of_range);
      if (!v || !std::isfinite(*v))
        return at(line_number, "column " + std::to_string(i + 1) + " (" + kColumns[i] + ") is '" +
                                   std::string(fields[i]) + "': expected a finite number");
      values[i] = *v;
    }
    Result<HmdEye> eye = eye_from_values(values);
    if (!eye.ok()) return at(line_number, eye.status().message());
    const double t = values[0];
    if (pending && t != pending->sample.t) {
      if (!(pending->has_left && pending->has_right)) return missing_eye(*pending);
      if (t < pending->sample.t) return at(line_number, "time goes backwards");
      track.samples.push_back(pending->sample);
      pending.reset();
    }
    if (!pending) pending = PendingSample{{t, {}, {}}, false, false, line_number};
    const bool left = fields[1] == "left";
    bool& seen = left ? pending->has_left : pending->has_right;
    if (seen)
      return at(line_number,
                "a second " + std::string(fields[1]) + " eye for t = " + number_text(t) + " s");
    seen = true;
    (left ? pending->sample.left : pending->sample.right) = *eye;
  }
  if (pending) {
    if (!(pending->has_left && pending->has_right)) return missing_eye(*pending);
    track.samples.push_back(pending->sample);
  }
  if (track.samples.empty()) return Status(ErrorCode::kParseError, source + ": no samples");
  return track;
}

Result<HmdTrack> read_hmd_track(const std::string& path) {
  STEREOCAST_ASSIGN_OR_RETURN(const std::string text,
                              read_text_file(path, "head track", kMaxTextFileBytes));
  return parse_hmd_track(text, path);
}

Result<View> hmd_eye_view(const HmdEye& eye, int width, int height) {
  STEREOCAST_RETURN_IF_ERROR(check_fov(eye.fov));
  if (width < 1 || height < 1)
    return Status(ErrorCode::kInvalidArgument, "an HMD eye image needs a positive size");
  const double l = std::tan(eye.fov.angle_left), r = std::tan(eye.fov.angle_right);
  const double u = std::tan(eye.fov.angle_up), d = std::tan(eye.fov.angle_down);
  const double dx = (r - l) / width, dy = (u - d) / height;
  const Mat3& R = eye.orientation;
  return View::from_uvo(eye.position, R * Vec3{dx, 0, 0}, R * Vec3{0, -dy, 0},
                        R * Vec3{l + dx / 2, u - dy / 2, -1}, width, height);
}

}  // namespace stereocast
