// stereocast-enc's inputs and side outputs: image files or numbered sequences, the rig, the
// distance maps users already have, and the --dump-* files.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stereocast/encoder.h"

namespace stereocast::enc_tool {

// Where a user's known distance map for one view comes from (at most one kind per view).
struct KnownMapSource {
  enum class Kind { kNone, kDisparity, kDepth, kDelta } kind = Kind::kNone;
  std::string path;  // a file or a printf pattern for sequences
};

struct InputSpec {
  std::string left, right;  // right may be empty
  std::string rig;          // may be empty: default cameras
  KnownMapSource known_left, known_right;
  double disparity_scale = 1;
  float disparity_unknown = 0;
};

// Frame paths: `pattern` itself when it has no '%', else pattern % n for n = first, first+1,
// ... while the file exists, starting at 0 or, if that is missing, 1.
std::vector<std::string> frame_paths(const std::string& pattern);
// The path of frame `index` (0-based in the sequence) given the first frame's number.
std::string frame_path(const std::string& pattern, int first_number, int index);
int first_frame_number(const std::string& pattern);

// Why loading failed, for exit codes.
enum class LoadFailure { kNone, kUnreadable, kInconsistent };

struct LoadedFrame {
  ViewInput left;
  std::optional<ViewInput> right;
};

struct Cameras {
  RigCamera left;
  std::optional<RigCamera> right;
  double baseline = 1;  // |C_right − C_left|, for disparity maps
  bool from_rig = false;
};

// Cameras from the rig (cameras 0 and 1) or the defaults for a `width` x `height` pair.
Result<Cameras> load_cameras(const InputSpec& spec, int width, int height, bool pair,
                             LoadFailure& failure);

// Reads frame `index` (its images and known maps) with `cameras`.
Result<LoadedFrame> load_frame(const InputSpec& spec, const Cameras& cameras, int first_number,
                               int index, LoadFailure& failure);

// Writes DIR/<camera name>.exr (or DIR/<camera name>_<frame>.exr for sequences).
Status dump_deltas(const std::string& directory, const std::vector<ReferenceView>& views,
                   std::optional<int> frame);
// Appends the inlier pairs as CSV lines "frame,left_x,left_y,right_x,right_y".
void append_matches(std::string& csv, int frame, const MatchReport& report);

}  // namespace stereocast::enc_tool
