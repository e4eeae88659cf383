// Display files (JSON, spec/display.md): the screen and viewer of a receiver, and optionally
// a scene placement that overrides the stream's.
//
//   {"screen": {"origin": [x, y, z], "right": [x, y, z], "down": [x, y, z],
//               "size_m": [W, H], "resolution": [Nx, Ny]},
//    "viewer": {"ipd_m": 0.063, "receiver_to_eyes_m": [x, y, z], "eye_axis": [1, 0, 0],
//               "nominal_distance_m": 0.6},
//    "placement": {"scale": s, "R": 3x3 row-major, "t": [x, y, z]}}        (optional)
//
// "origin" is the centre of pixel (0, 0) in the tracker frame, metres; "right" and "down" are
// the screen's unit axes. "viewer" may leave out any field (defaults: IPD 63 mm, no offset,
// eye axis +x, nominal distance 0.6 m).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "stereocast/display.h"
#include "stereocast/placement.h"
#include "stereocast/status.h"

namespace stereocast {

struct DisplaySetup {
  Display display;
  std::optional<Placement> placement;  // overrides the stream's placement when present
};

// kIoError (missing, not a regular file, unreadable: see read_text_file), kLimitExceeded (a
// file beyond kMaxTextFileBytes, a resolution beyond limits::kMaxSide), kParseError
// (malformed, naming the file and the field, or the line of a number JSON cannot hold), or
// the validation errors of Display::create and Placement::create, prefixed with the file name.
Result<DisplaySetup> read_display_file(const std::string& path);
Result<DisplaySetup> parse_display(std::string_view json_text, const std::string& source);

}  // namespace stereocast
