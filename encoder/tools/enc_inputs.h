// stereocast-enc's inputs and side outputs: image files or numbered sequences, the rig, the
// distance maps users already have, and the --dump-* files.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stereocast/encoder.h"
#include "stereocast/frame_pattern.h"

namespace stereocast::enc_tool {

// Where a user's known distance map for one view comes from (at most one kind per view).
struct KnownMapSource {
  enum class Kind { kNone, kDisparity, kDepth, kDelta } kind = Kind::kNone;
  std::string path;  // a file or a frame pattern (stereocast/frame_pattern.h) for sequences
};

struct InputSpec {
  std::string left, right;  // right may be empty
  std::string rig;          // may be empty: default cameras
  KnownMapSource known_left, known_right;
  double disparity_scale = 1;
  float disparity_unknown = 0;
};

// The file patterns of every input, parsed once: a bad pattern is a usage error naming its flag.
struct FrameSources {
  FramePattern left;
  std::optional<FramePattern> right, known_left, known_right;
  int first_number = 0;  // the number of the sequence's first frame: 0, or 1 if 0 is missing
  std::vector<std::string> left_frames;  // the left files, in order (one for a single pair)
  bool sequence = false;                 // the left input is a numbered pattern
};
// kInvalidArgument for a bad pattern (the message names the flag), kIoError when the left
// input matches no file or a name cannot be looked up (too long, permission).
Result<FrameSources> find_frames(const InputSpec& spec);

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
Result<Cameras> load_cameras(const InputSpec& spec, int width, int height, bool pair);

// Reads frame `index` (0-based in the sequence: its images and known maps) with `cameras`.
Result<LoadedFrame> load_frame(const InputSpec& spec, const FrameSources& sources,
                               const Cameras& cameras, int index);

// Writes DIR/<camera name>.exr (or DIR/<camera name>_<frame>.exr for sequences); refuses
// (kInvalidArgument) to replace any of `inputs`.
Status dump_deltas(const std::string& directory, const std::vector<ReferenceView>& views,
                   std::optional<int> frame, const std::vector<std::string>& inputs);
// Appends the inlier pairs as CSV lines "frame,left_x,left_y,right_x,right_y".
void append_matches(std::string& csv, int frame, const MatchReport& report);

}  // namespace stereocast::enc_tool
