// libFuzzer target for the display reader (spec/display.md): any bytes must be read, or
// refused with a Status, without a crash, a sanitizer report or a hang. An accepted display
// is used as the receiver would: the nominal eyes' views, through the placement if any.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "stereocast/display_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stereocast;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const Result<DisplaySetup> setup = parse_display(text, "fuzz");
  if (!setup.ok()) return 0;
  const Display& display = setup->display;
  Pose pose;
  pose.p = display.nominal_eye();
  const EyePair eyes = eyes_for_pose(display, pose);
  for (const Vec3& eye : {display.nominal_eye(), eyes.left, eyes.right}) {
    const Result<View> view = display.eye_view(eye);
    if (view.ok() && setup->placement) (void)setup->placement->view_to_scene(*view);
  }
  return 0;
}
