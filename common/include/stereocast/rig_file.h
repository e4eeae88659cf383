// Rig and camera files (JSON), shared by every tool (spec/rig.md):
//
//   {"cameras": [CAM, CAM, ...]}
//   CAM = {"name", "width", "height", "K": 3x3, "R": 3x3, "C": [x, y, z]}   P = Rᵀ·K⁻¹
//       | {"name", "width", "height", "C", "U", "V", "O"}                   P = [U | V | O]
//
// Matrices are row-major nested arrays, R maps world to camera. Names are unique and made of
// letters, digits, '-' and '_' (they become file names); sides are 1..limits::kMaxSide. v1
// has no lens distortion: a camera with a non-zero "distortion" entry is refused (undistort
// first). A camera is one form or the other: one giving both is refused.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stereocast/camera.h"
#include "stereocast/status.h"

namespace stereocast {

struct RigCamera {
  std::string name;
  View view;
  // Present when the camera was (or is to be) written as K, R, C; then view = from_krc(K, R, C).
  std::optional<Mat3> K, R;
};

// kIoError when the file is missing, not a regular file or unreadable, kLimitExceeded when it
// is larger than kMaxTextFileBytes (both checked before reading, see input_file.h) or declares
// a side beyond limits::kMaxSide; kParseError (naming the file, the camera index and name, and
// the problem) for malformed JSON or entries, including a camera given in both forms;
// kSingularCamera / kInvalidArgument for cameras that are not valid views.
Result<std::vector<RigCamera>> read_rig_file(const std::string& path);
// The same from text; `source` names it in messages.
Result<std::vector<RigCamera>> parse_rig(std::string_view json_text, const std::string& source);

// Writes cameras with K and R in the K, R, C form, the others as C, U, V, O.
Status write_rig_file(const std::string& path, const std::vector<RigCamera>& cameras);
std::string rig_to_json(const std::vector<RigCamera>& cameras);

// Letters, digits, '-' and '_', at least one character.
bool is_valid_camera_name(std::string_view name);

}  // namespace stereocast
