// What stereocast-eval-video-rd codes and compares against: sequences of access units with
// the true views at the cameras where the receiver renders them, held in memory (every coding
// is measured on the same frames), and the command line that sizes them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stereocast/access_unit.h"
#include "stereocast/camera.h"
#include "stereocast/image.h"
#include "stereocast/status.h"

namespace stereocast::eval {

struct Settings {
  std::string data = "../shared/data";
  // The photo sequence. The defaults are sized for CI; docs/video_rd.md gives the 1080p command.
  int width = 320, height = 180;
  int frames = 20;  // 0 = leave the photo sequence out
  double fps = 30;
  int every = 2;         // synthesise and compare every K-th unit (all are decoded)
  int euroc_frames = 2;  // 0 = leave EuRoC out; each frame's δ is estimated (seconds a frame)
  std::string preset = "medium";
  std::vector<int> crfs = {22, 27, 32, 37};  // the HEVC curves' points (BD-rates need 4)
  bool ssim = true;
  int threads = 2;  // the receiver's and the encoder's
  std::string csv, svg;
  std::string plot_from;  // --plot CSV: only redraw the figure from an earlier run's CSV
};

// Prints usage and returns nothing on a bad command line.
std::optional<Settings> parse_settings(int argc, char** argv);

struct Target {
  std::string name;
  View view;
  bool between = true;  // between the references, or beside them
};

struct Source {
  std::string name;
  int width = 0, height = 0;
  double fps = 25;
  double px_per_delta = 1;  // classic disparity (px) of one unit of δ: baseline / |U|
  double target_rate = 0;   // bits/s of the target at this size; 0: none
  std::vector<AccessUnit> units;
  std::vector<Target> targets;
  std::vector<std::vector<Image>> truth;  // [unit][target]; empty for units not compared
  std::string note;                       // how the input was made, for the summary
};

// The photo-textured synthetic sequence (Cones' im2 and Tsukuba's view1 as textures), its
// exact δ as the input, true views rendered at α = −0.25, 0.25, 0.5, 0.75, 1.25 of the
// baseline (α = 0: left reference, 1: right). The target rate is 15 Mbit/s scaled from
// 1920x1080 at 30 fps by pixels and frame rate.
Result<Source> photo_source(const Settings& settings);

// EuRoC V1_01's left camera, undistorted onto its ideal pinhole with δ estimated from each
// stereo pair by SequenceEncoder (as stereocast-enc encodes sequences), as a one-view stream; the
// truth is the right camera's image undistorted onto its ideal camera (what encode_frame returns
// for it).
Result<Source> euroc_source(const Settings& settings);

}  // namespace stereocast::eval
