// The two rendering modes of stereocast-dec, over a decoded stream.
#pragma once

#include <string>
#include <vector>

#include "stereocast/composite.h"
#include "stereocast/display_file.h"
#include "stereocast/head_track.h"
#include "stereocast/rig_file.h"
#include "stereocast/stereo_layout.h"
#include "stereocast/unit_references.h"

namespace stereocast::dec {

struct RenderSettings {
  std::string output_dir;
  std::string delta_dir;       // empty: no δ' files
  std::string holes_dir;       // empty: no hole masks
  SynthesisOptions synthesis;  // its `exposure` is taken from each unit
  StereoLayout layout = StereoLayout::kSeparate;
  int threads = 1;
  // Each track sample's pose is predicted this far ahead (seconds) from the samples up to it:
  // the latency from tracker to display (0: the samples as they are).
  double predict_s = 0;
  bool verbose = false;
};

struct RenderSummary {
  long images = 0;           // eye or camera images synthesised
  long skipped = 0;          // samples or cameras that could not be rendered (reported)
  double seconds = 0;        // synthesis only (not decoding or file writing)
  double hole_fraction = 0;  // mean over images, before hole filling
  Status first_error;        // the first rendering or output error, if any
};

// Renders every camera for every unit: DIR/<name>.png for one unit, else
// DIR/<name>_<the unit's position in the stream, 0-based, 6 digits>.png. A camera that sees
// nothing of the scene is reported and not written.
RenderSummary render_cameras(const std::vector<UnitReferences>& units,
                             const std::vector<RigCamera>& cameras, const RenderSettings& settings);

// One stereo frame per track sample, from the latest unit whose time is not after the
// sample's (the first unit for samples before it), seen through `placement`.
RenderSummary render_track(const std::vector<UnitReferences>& units,
                           const std::vector<double>& unit_seconds, const Display& display,
                           const Placement& placement, const HeadTrack& track,
                           const RenderSettings& settings);

}  // namespace stereocast::dec
