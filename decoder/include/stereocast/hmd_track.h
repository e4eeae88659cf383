// Head-mounted-display tracks (spec/track.md, "HMD tracks"): text, one line per eye and time,
//
//   t, eye, px, py, pz, qx, qy, qz, qw, angle_left, angle_right, angle_up, angle_down
//
// with `eye` "left" or "right", the eye's position (m) and orientation in the tracker frame
// (a quaternion in OpenXR's x, y, z, w order, rotating the eye's frame into the tracker's),
// and the four half-angles of its asymmetric field of view in radians as OpenXR's XrView
// gives them (angle_left and angle_down negative for a view that spans the axis). The eye
// looks along its −z with +x right and +y up (OpenXR's view space). Each time has exactly one
// line per eye; both eyes of a time share its t exactly.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "stereocast/camera.h"
#include "stereocast/geometry.h"
#include "stereocast/status.h"

namespace stereocast {

// Half-angles (radians) of the image's edges from the eye's −z axis: tan(left) .. tan(right)
// across, tan(down) .. tan(up) upward, at unit distance.
struct EyeFov {
  double angle_left = -0.8, angle_right = 0.8, angle_up = 0.8, angle_down = -0.8;
};

struct HmdEye {
  Vec3 position;
  Mat3 orientation = Mat3::identity();  // eye frame -> tracker frame
  EyeFov fov;
};

struct HmdSample {
  double t = 0;  // seconds
  HmdEye left, right;
};

struct HmdTrack {
  std::vector<HmdSample> samples;  // times increasing
};

// Whether `text` is an HMD track rather than one of read_head_track's formats: its first data
// line's second field is "left" or "right" (lines before it that start with a word, a header,
// are skipped, as are blank and '#' lines).
bool is_hmd_track(std::string_view text);

// kIoError / kLimitExceeded as read_head_track, or kParseError naming the file and line: a
// wrong column count, an eye that is not "left" or "right", a field that is not a finite
// number (by column name), a position beyond 1e6 m or a zero quaternion, a half-angle not
// within (−π/2, π/2) or an empty field (left >= right, down >= up), an eye given twice for one
// time or missing for a time, times that go backwards, or no samples at all.
Result<HmdTrack> read_hmd_track(const std::string& path);
Result<HmdTrack> parse_hmd_track(std::string_view text, const std::string& source);

// The eye's view at `width` x `height` pixels: C = position; pixel edges at the field's
// edges, so pixel (x, y) sees along R·(tan l + (x + ½)·Δx, tan u − (y + ½)·Δy, −1) with
// Δx = (tan r − tan l) / width, Δy = (tan u − tan d) / height. kInvalidArgument for a field
// parse_hmd_track would refuse or a size that is not positive.
Result<View> hmd_eye_view(const HmdEye& eye, int width, int height);

}  // namespace stereocast
