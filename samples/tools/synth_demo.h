// `stereocast-synth demo`: the whole receiver on a synthetic scene. Renders the scene's
// hyper-stereo reference pair, places it in front of a desktop display, and for a head that
// sways side to side synthesises each eye's view from both references, writing stereo frames.
#pragma once

#include <CLI/CLI.hpp>

#include "tool_steps.h"

namespace stereocast::synth_tool {

Subcommand add_demo_command(CLI::App& app);

}  // namespace stereocast::synth_tool
