// Writes a synthetic sequence as numbered files, the input of the encoder's sequences
// (README, "Sequences"):
//
//   DIR/left_%04d.png, DIR/right_%04d.png              the rig's images, frames from 0
//   DIR/left_delta_%04d.exr, DIR/right_delta_%04d.exr  their exact δ (float, channel "delta")
//   DIR/rig.json                                       the rig at frame 0 (spec/rig.md)
//   DIR/rig_%04d.json                                  the rig of every frame, when it moves
//   DIR/truth/<name>_%04d.png                          the true view of each truth camera
//   DIR/timestamps.csv                                 frame,timestamp_ns (as EuRoC's)
//
// Truth cameras stay where their file puts them, in the rig's world frame, as the decoder's
// cameras do for every unit of a stream.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stereocast/rig_file.h"
#include "stereocast/status.h"
#include "stereocast/synth_sequence.h"

namespace stereocast::synth {

struct SequenceFiles {
  std::string dir;  // created with its parents if needed
  std::int64_t frames = 1;
  int width = 480, height = 360;
  double fps = 25;  // only names the frames' times: frame f is at f / fps seconds
  std::vector<RigCamera> truth;
};

// The time of `frame` in nanoseconds, rounded to the nearest.
std::int64_t timestamp_ns(std::int64_t frame, double fps);

// kInvalidArgument for frames outside 1..kMaxSequenceFrames, a side outside
// 1..limits::kMaxSide or fps outside [0.001, 1e6]; kIoError when a file cannot be written.
// `progress`, if given, is called after each frame with its index.
Status write_sequence(const Sequence& sequence, const SequenceFiles& files,
                      const std::function<void(std::int64_t frame)>& progress = {});

}  // namespace stereocast::synth
