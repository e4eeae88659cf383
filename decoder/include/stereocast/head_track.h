// Head tracks (text, spec/track.md): one tracker sample per line. The format is recognised
// from the header or the column count; fields are separated by commas or white space; blank
// lines and lines starting with '#' are skipped.
//
//   matrix:     t m00 m01 m02 m03 m10 ... m33      receiver -> tracker, row-major, t seconds
//   quaternion: t px py pz qw qx qy qz             position (m) and unit quaternion
//   pose trace: header "X,Y,Z,Yaw,Pitch,Roll", one row per output frame (the MPEG immersive
//               video pose-trace CSV): metres and degrees, X forward, Y left, Z up.
//
// Pose traces are relative to the viewer's rest position, which is placed at `trace_origin`
// (normally the display's nominal eye). Their axes map to the tracker frame as
// x = −Y, y = Z, z = −X (x right, y up, the viewer looking along −z, as in the sample display
// files), and their angles give R = Rz(yaw)·Ry(−pitch)·Rx(roll) in trace axes: yaw turns the
// head left, pitch tilts it up, roll tilts it to the right. Row i is shown at t = i / frame_rate.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "stereocast/display.h"
#include "stereocast/status.h"

namespace stereocast {

enum class TrackFormat { kMatrix, kQuaternion, kPoseTrace };

struct TrackSample {
  double t = 0;  // seconds
  Pose pose;
};

struct HeadTrack {
  TrackFormat format = TrackFormat::kMatrix;
  std::vector<TrackSample> samples;
};

struct TrackReadOptions {
  Vec3 trace_origin;       // tracker position of a pose trace's (0, 0, 0)
  double frame_rate = 30;  // pose traces: rows per second
};

// kIoError (missing, not a regular file, unreadable: see read_text_file), kLimitExceeded (a
// file beyond kMaxTextFileBytes), or kParseError naming the file and the line: a wrong column
// count, a field that is not a finite number (named by column), a pose that is not valid (see
// pose_from_matrix and pose_from_quaternion; trace rows go through pose_from_matrix), times
// that go backwards, or no samples at all.
Result<HeadTrack> read_head_track(const std::string& path, const TrackReadOptions& options = {});
Result<HeadTrack> parse_head_track(std::string_view text, const std::string& source,
                                   const TrackReadOptions& options = {});

}  // namespace stereocast
