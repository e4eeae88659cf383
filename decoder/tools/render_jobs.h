// The two rendering modes of stereocast-dec, over a Decoder: each unit is rendered as soon as
// it is decoded, and the files are written on a thread of their own, so writing overlaps the
// synthesis of the next frame.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "stereocast/decoder.h"
#include "stereocast/head_track.h"
#include "stereocast/hmd_track.h"
#include "stereocast/quilt.h"
#include "stereocast/rig_file.h"
#include "stereocast/stereo_layout.h"

namespace stereocast::dec {

struct RenderSettings {
  std::string input;  // the stream's name, for messages
  std::string output_dir;
  std::string delta_dir;  // empty: no δ' files
  std::string holes_dir;  // empty: no hole masks
  StereoLayout layout = StereoLayout::kSeparate;
  // Each track sample's pose is predicted this far ahead (seconds) from the samples up to it:
  // the latency from tracker to display (0: the samples as they are).
  double predict_s = 0;
  bool verbose = false;
  // render_cameras: called once each unit's views are rendered (a live receiver's bookkeeping).
  std::function<void(const Decoder&)> on_unit;
};

struct RenderSummary {
  long images = 0;               // eye or camera images synthesised
  long frames = 0;               // units (cameras) or track samples (stereo frames) rendered
  long skipped = 0;              // samples or cameras that could not be rendered (reported)
  double synthesis_seconds = 0;  // synthesis only, every frame (not decoding or writing)
  double worst_frame_seconds = 0;
  double wall_seconds = 0;   // the whole run: decoding, synthesis and writing
  double hole_fraction = 0;  // mean over images, before hole filling
  Status first_error;        // the first rendering or output error, if any
  bool damaged = false;      // the stream had damaged units (reported, skipped)
};

// Prints the damage the decoder met since the last call (one line each, with its spec §10
// identifier and byte offset); true when there was any.
bool report_stream_errors(Decoder& decoder, const std::string& input);

// Both start from the decoder's current unit (the caller has made the first one current).

// Renders every camera for every unit: DIR/<name>.png when the stream has one unit, else
// DIR/<name>_<the unit's position in the stream, 0-based, 6 digits>.png. A camera that sees
// nothing of the scene is reported and not written.
RenderSummary render_cameras(Decoder& decoder, const std::vector<RigCamera>& cameras,
                             const RenderSettings& settings);

// One stereo frame per track sample (DIR/<sample, 6 digits>_left.png and _right.png, or
// DIR/<sample>.png for a combined layout), from the latest unit whose time is not after the
// sample's (the first unit for samples before it). The decoder's display must be set.
RenderSummary render_track(Decoder& decoder, const HeadTrack& track,
                           const RenderSettings& settings);

// The same for a head-mounted display's track: each eye's own pose and field of view, at
// `display`'s resolution (its screen otherwise unused; its placement, the decoder's).
RenderSummary render_hmd_track(Decoder& decoder, const HmdTrack& track, const Display& display,
                               const RenderSettings& settings);

// One quilt per unit (spec/quilt.md): DIR/<the unit's position, 6 digits>_qs<C>x<R>a<aspect>.png,
// the views of `layout` on `display`, each tile at the display's resolution. The δ' and hole
// files are quilts too. The decoder's display must be set.
RenderSummary render_quilts(Decoder& decoder, const Display& display, const QuiltLayout& layout,
                            const RenderSettings& settings);

}  // namespace stereocast::dec
