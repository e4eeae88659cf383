// Steps that the stereocast-synth subcommands share.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "stereocast/status.h"

namespace stereocast::synth_tool {

// Larger images are surely a typing mistake, and would take minutes to render.
inline constexpr int kMaxImageSide = 16384;

// A registered subcommand and what runs it.
struct Subcommand {
  CLI::App* command;
  std::function<Status()> run;
};

// Creates `dir` and its parents (kIoError naming the directory on failure).
Status make_output_directory(const std::string& dir);
// "640x480" -> (640, 480), sides in 1..kMaxImageSide.
Status parse_size(const std::string& text, int& width, int& height);

}  // namespace stereocast::synth_tool
