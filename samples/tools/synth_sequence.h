// `stereocast-synth sequence`: a scene in motion as numbered frames with exact δ, to measure
// video coding on (stereocast/synth_sequence_files.h lists the files).
#pragma once

#include <CLI/CLI.hpp>

#include "tool_steps.h"

namespace stereocast::synth_tool {

Subcommand add_sequence_command(CLI::App& app);

}  // namespace stereocast::synth_tool
