// stereocast-enc's inputs and side outputs: the pictures (images, numbered sequences, videos,
// frame-packed pictures), the range of frames, their timestamps, the rig (lenses undone here),
// the distance maps users already have, and the --dump-* files.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "picture_source.h"
#include "stereocast/encoder.h"
#include "stereocast/frame_pattern.h"
#include "undistortion.h"

namespace stereocast::enc_tool {

// Where a user's known distance map for one view comes from (at most one kind per view).
struct KnownMapSource {
  enum class Kind { kNone, kDisparity, kDepth, kDelta } kind = Kind::kNone;
  std::string path;  // a file or a frame pattern (stereocast/frame_pattern.h) for sequences
};

struct InputSpec {
  std::string left, right;   // right may be empty
  std::string frame_packed;  // instead of left and right
  Packing packing = Packing::kSideBySide;
  std::string rig;         // may be empty: default cameras
  std::string timestamps;  // CSV frame,timestamp_ns for image sequences
  KnownMapSource known_left, known_right;
  double disparity_scale = 1;
  float disparity_unknown = 0;
  std::int64_t start = 0;              // 0-based index of the first frame to encode
  std::optional<std::int64_t> frames;  // at most this many
  double fps = 25;                     // image sequences without --timestamps
};

struct Cameras {
  RigCamera left;
  std::optional<RigCamera> right;
  double baseline = 1;  // |C_right − C_left|, for disparity maps
  bool from_rig = false;
  // The rig's lenses, undone before encoding; the cameras above are then the ideal ones.
  std::optional<Undistorter> left_lens, right_lens;
};

// Cameras from the rig (cameras 0 and 1) or the defaults for a `width` x `height` pair.
Result<Cameras> load_cameras(const InputSpec& spec, int width, int height, bool pair);

struct LoadedFrame {
  ViewInput left;
  std::optional<ViewInput> right;
  std::int64_t index = 0;      // 0-based in the source
  std::int64_t timestamp = 0;  // in 1/90000 s
};

// The frames to encode, in order. Errors, by what the user did wrong: kInvalidArgument for
// usage (a bad pattern, naming its flag; --start past the end; --timestamps with a video),
// kSizeMismatch for inputs that do not go together (left and right of different sizes, frame
// counts or rates, a packing that does not divide the picture), kIoError /
// kUnsupportedFormat / kParseError / kLimitExceeded for inputs that cannot be read.
class FrameReader {
 public:
  static Result<FrameReader> open(const InputSpec& spec);

  int view_width() const { return view_width_; }
  int view_height() const { return view_height_; }
  bool pair() const { return pair_; }
  // Several frames may come (a numbered sequence or a video): outputs are named by frame.
  bool sequence() const { return sequence_; }
  bool has_alpha() const { return left_->has_alpha(); }
  const std::string& name() const { return left_->name(); }  // the left (or packed) input
  // Frames per second: a video's own rate when it declares one; for an image sequence with
  // --timestamps, the mean rate of the frames taken; else --fps.
  double frame_rate() const;
  // Frames it will give; -1 when only the end of a video tells.
  std::int64_t total() const { return total_; }
  // Every file the run reads (no output may replace one).
  std::vector<std::string> files() const;

  // The next frame with its known maps, undistorted for `cameras`; nothing after the last.
  Result<std::optional<LoadedFrame>> next(const Cameras& cameras);

 private:
  FrameReader() = default;
  InputSpec spec_;
  std::shared_ptr<PictureSource> left_, right_;  // right_ is empty for a single or packed input
  std::optional<FramePattern> known_left_, known_right_;
  std::vector<std::optional<std::int64_t>> timestamp_ns_;  // by frame index, from --timestamps
  int view_width_ = 0, view_height_ = 0;
  bool pair_ = false, sequence_ = false;
  std::int64_t total_ = -1, done_ = 0, last_timestamp_ = 0;
};

// kInvalidArgument ("WHAT OUTPUT is the input INPUT: it would be overwritten") when `output`
// is an existing file that is one of `inputs` (through any path or link); "" and "-" pass.
Status check_not_an_input(const std::string& output, const char* what,
                          const std::vector<std::string>& inputs);

// Writes DIR/<camera name>.exr (or DIR/<camera name>_<frame>.exr for sequences); refuses
// (kInvalidArgument) to replace any of `inputs`.
Status dump_deltas(const std::string& directory, const std::vector<ReferenceView>& views,
                   std::optional<std::int64_t> frame, const std::vector<std::string>& inputs);
// Appends the inlier pairs as CSV lines "frame,left_x,left_y,right_x,right_y".
void append_matches(std::string& csv, std::int64_t frame, const MatchReport& report);

// The times of a `frame,timestamp_ns` CSV (EuRoC's timestamps.csv): an optional header line,
// then one line per frame (0-based, as --start counts), in nanoseconds. kParseError naming
// the file and line for anything else, a frame given twice, or times that do not increase.
Result<std::vector<std::optional<std::int64_t>>> read_timestamps(const std::string& path);

}  // namespace stereocast::enc_tool
