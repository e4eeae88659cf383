// Rig and camera files (JSON), shared by every tool (spec/rig.md):
//
//   {"cameras": [CAM, CAM, ...]}
//   CAM = {"name", "width", "height", "K": 3x3, "R": 3x3, "C": [x, y, z]   P = Rᵀ·K⁻¹
//          [, "distortion": [k1, k2, p1, p2(, k3)]]}
//       | {"name", "width", "height", "C", "U", "V", "O"}                   P = [U | V | O]
//
// Matrices are row-major nested arrays, R maps world to camera. Names are unique and made of
// letters, digits, '-' and '_' (they become file names); sides are 1..limits::kMaxSide. A
// camera is one form or the other: one giving both is refused. Lens distortion (OpenCV's
// radial-tangential model) belongs to the K, R, C form only, since it acts on K⁻¹'s normalised
// coordinates; streams never carry it (the encoder undistorts, spec/rig.md).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stereocast/camera.h"
#include "stereocast/status.h"

namespace stereocast {

// OpenCV's radial-tangential lens model on normalised image coordinates (x, y) = K⁻¹·pixel:
// an ideal point (x, y) at radius r is imaged at
//   x_d = x·(1 + k1·r² + k2·r⁴ + k3·r⁶) + 2·p1·x·y + p2·(r² + 2·x²)
//   y_d = y·(1 + k1·r² + k2·r⁴ + k3·r⁶) + p1·(r² + 2·y²) + 2·p2·x·y
struct LensDistortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  bool has_k3 = false;  // given (and written back) as five coefficients

  void distort(double x, double y, double& xd, double& yd) const {
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  }
};

struct RigCamera {
  std::string name;
  View view;
  // Present when the camera was (or is to be) written as K, R, C; then view = from_krc(K, R, C).
  std::optional<Mat3> K, R;
  // Present (with K and R) when the images are those of a distorting lens: `view` is then the
  // ideal pinhole camera the undistorted images have. An all-zero entry reads as absent.
  std::optional<LensDistortion> distortion = std::nullopt;
};

// kIoError when the file is missing, not a regular file or unreadable, kLimitExceeded when it
// is larger than kMaxTextFileBytes (both checked before reading, see input_file.h) or declares
// a side beyond limits::kMaxSide; kParseError (naming the file, the camera index and name, and
// the problem) for malformed JSON or entries, including a camera given in both forms or
// distortion with the U, V, O form; kSingularCamera / kInvalidArgument for cameras that are not
// valid views, and kInvalidArgument for a lens model that folds within the image (check_lens).
Result<std::vector<RigCamera>> read_rig_file(const std::string& path);
// The same from text; `source` names it in messages.
Result<std::vector<RigCamera>> parse_rig(std::string_view json_text, const std::string& source);

// kInvalidArgument unless `lens` can be undone everywhere in a `width` x `height` image with
// intrinsics K: every coefficient finite, and the map from ideal to imaged points one-to-one
// over the ideal points the image's pixels come from. The radial map r -> r·(1 + k1·r² + ...)
// must increase until it reaches the radius of the image's farthest corner (beyond its maximum
// two ideal radii image to one pixel, and no undistortion is right), and the whole map's
// Jacobian must stay positive there (the tangential terms can fold it too).
Status check_lens(const LensDistortion& lens, const Mat3& K, int width, int height);

// Writes cameras with K and R in the K, R, C form, the others as C, U, V, O.
Status write_rig_file(const std::string& path, const std::vector<RigCamera>& cameras);
std::string rig_to_json(const std::vector<RigCamera>& cameras);

// Letters, digits, '-' and '_', at least one character.
bool is_valid_camera_name(std::string_view name);

}  // namespace stereocast
