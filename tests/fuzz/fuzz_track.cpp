// libFuzzer target for the head-track reader (spec/track.md: matrix, quaternion and pose-trace
// rows, told apart by the text itself): any bytes must be read, or refused with a Status,
// without a crash, a sanitizer report or a hang. The eyes of each accepted sample are put in
// front of a desktop screen, as the receiver does.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "stereocast/head_track.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stereocast;
  static const Display display = centred_display(0.531, 0.299, 1920, 1080, 0.6).value();
  TrackReadOptions options;
  options.trace_origin = display.nominal_eye();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const Result<HeadTrack> track = parse_head_track(text, "fuzz", options);
  if (!track.ok()) return 0;
  for (const TrackSample& sample : track->samples) {
    const EyePair eyes = eyes_for_pose(display, sample.pose);
    (void)display.eye_view(eyes.left);
    (void)display.eye_view(eyes.right);
  }
  return 0;
}
