#include "stereocast/display.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stereocast/limits.h"

namespace stereocast {
namespace {

// Screen axes and the eye axis are measured or typed in: unit and orthogonal to this.
constexpr double kAxisTolerance = 1e-6;
// Tracker rotations are noisy; anything closer than this to a rotation is accepted.
constexpr double kRotationTolerance = 1e-4;
// No screen, viewer or head is a thousand kilometres from the tracker (spec/display.md): a
// coordinate beyond this is a broken file or tracker, reported as such rather than as the
// geometric error (an eye "behind the screen") it would otherwise become.
constexpr double kMaxMetres = 1e6;

std::string to_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

std::string to_text(const Vec3& v) {
  return "(" + to_text(v.x) + ", " + to_text(v.y) + ", " + to_text(v.z) + ")";
}

Status invalid(std::string message) {
  return Status(ErrorCode::kInvalidArgument, std::move(message));
}

Status check_positive(const char* name, double value) {
  if (std::isfinite(value) && value > 0 && value <= kMaxMetres) return Status::Ok();
  return invalid(std::string(name) + " must be positive and at most " + to_text(kMaxMetres) +
                 " m, got " + to_text(value));
}

// Finite and within kMaxMetres of the tracker origin on every axis.
Status check_position(const std::string& name, const Vec3& p) {
  if (is_finite(p) && std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) <= kMaxMetres)
    return Status::Ok();
  return invalid(name + " " + to_text(p) + " is not a plausible position: coordinates must be " +
                 "finite and at most " + to_text(kMaxMetres) + " m");
}

Status check_unit(const char* name, const Vec3& v) {
  if (is_finite(v) && std::abs(norm(v) - 1) <= kAxisTolerance) return Status::Ok();
  return invalid(std::string(name) + " must be a unit vector, got " + to_text(v) + " (length " +
                 to_text(norm(v)) + ")");
}

Status validate_screen(const Screen& screen) {
  STEREOCAST_RETURN_IF_ERROR(check_position("screen origin S0", screen.origin));
  STEREOCAST_RETURN_IF_ERROR(check_unit("screen right axis", screen.right));
  STEREOCAST_RETURN_IF_ERROR(check_unit("screen down axis", screen.down));
  const double cosine = dot(screen.right, screen.down);
  if (std::abs(cosine) > kAxisTolerance)
    return invalid("screen right and down axes must be orthogonal, their dot product is " +
                   to_text(cosine));
  STEREOCAST_RETURN_IF_ERROR(check_positive("screen width_m", screen.width_m));
  STEREOCAST_RETURN_IF_ERROR(check_positive("screen height_m", screen.height_m));
  const std::string resolution =
      std::to_string(screen.width_px) + "x" + std::to_string(screen.height_px);
  if (screen.width_px <= 0 || screen.height_px <= 0)
    return invalid("screen resolution must be positive, got " + resolution);
  // Each eye image has the screen's size: refused here, before any receiver allocates one.
  if (!limits::side_ok(screen.width_px, screen.height_px))
    return Status(ErrorCode::kLimitExceeded, "screen resolution " + resolution +
                                                 " exceeds the limit of " +
                                                 std::to_string(limits::kMaxSide) + " a side");
  return Status::Ok();
}

Status validate_viewer(const Viewer& viewer) {
  STEREOCAST_RETURN_IF_ERROR(check_positive("viewer ipd_m", viewer.ipd_m));
  STEREOCAST_RETURN_IF_ERROR(
      check_position("viewer receiver_to_eyes_m", viewer.receiver_to_eyes_m));
  STEREOCAST_RETURN_IF_ERROR(check_unit("viewer eye_axis", viewer.eye_axis));
  return check_positive("viewer nominal_distance_m", viewer.nominal_distance_m);
}

// The polar factor of a near-rotation, by Newton's iteration R ← (R + R⁻ᵀ)/2, which
// converges quadratically: from the accepted 1e-4 it reaches rounding in three steps. An
// exact rotation keeps the eyes exactly IPD apart whatever the tracker's noise.
Mat3 nearest_rotation(Mat3 R) {
  for (int step = 0; step < 8; ++step) {
    const std::optional<Mat3> R_inverse = inverse(R);
    assert(R_inverse && "a near-rotation is never singular");
    const Mat3 R_inverse_transposed = R_inverse->transposed();
    Mat3 next;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) next(r, c) = 0.5 * (R(r, c) + R_inverse_transposed(r, c));
    const double change = max_abs_difference(next, R);
    R = next;
    if (change < 1e-15) break;
  }
  return R;
}

// The lower median of the depth Z = (d·n̂0)/δ over view 0's known samples, δ = 0 counting
// as infinitely far. The lower one, so that a map exactly half at infinity still has a
// finite median.
Result<double> median_depth(const View& view0, const DeltaMap& delta0) {
  const Vec3 axis = view0.optical_axis();
  // U and V are orthogonal to the optical axis, so d(x, y)·n̂0 = O·n̂0 for every pixel.
  const double axial_length = dot(view0.O(), axis);
  std::vector<double> finite_depths;
  finite_depths.reserve(delta0.size());
  std::size_t known = 0;
  for (std::size_t i = 0; i < delta0.size(); ++i) {
    const float delta = delta0.data()[i];
    if (!is_known_delta(delta)) continue;
    ++known;
    if (delta > 0) finite_depths.push_back(axial_length / static_cast<double>(delta));
  }
  if (known == 0) return invalid("view 0's δ map has no known sample: no depth to place");
  if (2 * finite_depths.size() < known)
    return invalid("only " + std::to_string(finite_depths.size()) + " of view 0's " +
                   std::to_string(known) +
                   " known δ samples are at finite depth; at least half are needed to place "
                   "the scene at its median depth");
  const auto median = finite_depths.begin() + static_cast<std::ptrdiff_t>((known - 1) / 2);
  std::nth_element(finite_depths.begin(), median, finite_depths.end());
  return *median;
}

}  // namespace

Result<Display> Display::create(const Screen& screen, const Viewer& viewer) {
  STEREOCAST_RETURN_IF_ERROR(validate_screen(screen));
  STEREOCAST_RETURN_IF_ERROR(validate_viewer(viewer));
  return Display(screen, viewer);
}

Vec3 Display::normal() const { return normalized(cross(screen_.right, screen_.down)); }

Vec3 Display::centre() const {
  const Vec3 pixel_right = (screen_.width_m / screen_.width_px) * screen_.right;
  const Vec3 pixel_down = (screen_.height_m / screen_.height_px) * screen_.down;
  return screen_.origin + ((screen_.width_px - 1) / 2.0) * pixel_right +
         ((screen_.height_px - 1) / 2.0) * pixel_down;
}

Vec3 Display::nominal_eye() const { return centre() - viewer_.nominal_distance_m * normal(); }

Result<View> Display::eye_view(const Vec3& eye) const {
  // An absurd eye (a tracker's 1e300) is reported as such, not as one "behind the screen".
  STEREOCAST_RETURN_IF_ERROR(check_position("eye", eye));
  const double behind = dot(eye - screen_.origin, normal());
  const auto on_or_behind = [&] {
    return Status(ErrorCode::kEyeBehindScreen,
                  "eye " + to_text(eye) + " is " + to_text(behind) +
                      " m behind the screen plane ((E − S0)·n̂ must be negative)");
  };
  if (!(behind < 0)) return on_or_behind();
  const Vec3 U = (screen_.width_m / screen_.width_px) * screen_.right;
  const Vec3 V = (screen_.height_m / screen_.height_px) * screen_.down;
  Result<View> view =
      View::from_uvo(eye, U, V, screen_.origin - eye, screen_.width_px, screen_.height_px);
  // Only an eye within rounding of the screen plane makes [U'|V'|O'] singular.
  if (!view.ok() && view.status().code() == ErrorCode::kSingularCamera) return on_or_behind();
  return view;
}

Result<Pose> pose_from_matrix(const std::array<double, 16>& row_major) {
  for (std::size_t i = 0; i < row_major.size(); ++i)
    if (!std::isfinite(row_major[i]))
      return invalid("pose matrix entry [" + std::to_string(i / 4) + "][" + std::to_string(i % 4) +
                     "] is " + to_text(row_major[i]));
  if (row_major[12] != 0 || row_major[13] != 0 || row_major[14] != 0 || row_major[15] != 1)
    return invalid("pose matrix last row is (" + to_text(row_major[12]) + ", " +
                   to_text(row_major[13]) + ", " + to_text(row_major[14]) + ", " +
                   to_text(row_major[15]) + "), a rigid pose needs (0, 0, 0, 1)");
  const auto at = [&](int r, int c) { return row_major[static_cast<std::size_t>(4 * r + c)]; };
  const Mat3 R = Mat3::from_rows({at(0, 0), at(0, 1), at(0, 2)}, {at(1, 0), at(1, 1), at(1, 2)},
                                 {at(2, 0), at(2, 1), at(2, 2)});
  const double orthogonality_error = max_abs_difference(R.transposed() * R, Mat3::identity());
  if (orthogonality_error > kRotationTolerance)
    return invalid(
        "pose rotation is not orthonormal: max |RᵀR − I| = " + to_text(orthogonality_error) +
        " (tolerance " + to_text(kRotationTolerance) + ")");
  const double det = R.determinant();
  if (det < 0) return invalid("pose rotation is a reflection (det R = " + to_text(det) + ")");
  const Vec3 p{at(0, 3), at(1, 3), at(2, 3)};
  STEREOCAST_RETURN_IF_ERROR(check_position("pose position", p));
  return Pose{nearest_rotation(R), p};
}

Result<Pose> pose_from_quaternion(const Vec3& position, double qw, double qx, double qy,
                                  double qz) {
  STEREOCAST_RETURN_IF_ERROR(check_position("pose position", position));
  const std::string as_text =
      "(" + to_text(qw) + ", " + to_text(qx) + ", " + to_text(qy) + ", " + to_text(qz) + ")";
  if (!std::isfinite(qw) || !std::isfinite(qx) || !std::isfinite(qy) || !std::isfinite(qz))
    return invalid("pose quaternion must be finite, got " + as_text);
  // Dividing by the largest component first keeps tiny quaternions from underflowing.
  const double largest = std::max({std::abs(qw), std::abs(qx), std::abs(qy), std::abs(qz)});
  if (largest == 0) return invalid("pose quaternion is zero: it gives no rotation");
  double w = qw / largest, x = qx / largest, y = qy / largest, z = qz / largest;
  const double length = std::sqrt(w * w + x * x + y * y + z * z);
  w /= length, x /= length, y /= length, z /= length;
  const Mat3 R =
      Mat3::from_rows({1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                      {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                      {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)});
  return Pose{R, position};
}

Result<Display> centred_display(double width_m, double height_m, int width_px, int height_px,
                                double nominal_distance_m) {
  Screen screen;
  screen.width_m = width_m;
  screen.height_m = height_m;
  screen.width_px = width_px;
  screen.height_px = height_px;
  screen.right = {1, 0, 0};
  screen.down = {0, -1, 0};
  if (width_px > 0 && height_px > 0) {
    const Vec3 u = screen.right * (width_m / width_px), v = screen.down * (height_m / height_px);
    screen.origin = -(u * ((width_px - 1) / 2.0) + v * ((height_px - 1) / 2.0));
  }
  Viewer viewer;
  viewer.nominal_distance_m = nominal_distance_m;
  return Display::create(screen, viewer);
}

EyePair eyes_for_pose(const Display& display, const Pose& pose) {
  const Viewer& viewer = display.viewer();
  const Vec3 midpoint = pose.p + pose.R * viewer.receiver_to_eyes_m;
  const Vec3 half_ipd = (viewer.ipd_m / 2) * (pose.R * viewer.eye_axis);
  return {midpoint - half_ipd, midpoint + half_ipd};
}

Result<Placement> default_placement(const Display& display, const View& view0,
                                    const DeltaMap& delta0) {
  const Vec3 centre[] = {view0.C()};
  return default_placement(display, view0, delta0, centre);
}

Result<Placement> default_placement(const Display& display, const View& view0,
                                    const DeltaMap& delta0,
                                    std::span<const Vec3> reference_centres) {
  if (reference_centres.empty()) return invalid("no reference centre to place");
  Vec3 mean{0, 0, 0};
  for (const Vec3& c : reference_centres) {
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
      return invalid("a reference centre is not finite");
    mean = mean + c * (1.0 / double(reference_centres.size()));
  }
  if (delta0.width() != view0.width() || delta0.height() != view0.height())
    return Status(ErrorCode::kSizeMismatch,
                  "view 0 is " + std::to_string(view0.width()) + "x" +
                      std::to_string(view0.height()) + " but its δ map is " +
                      std::to_string(delta0.width()) + "x" + std::to_string(delta0.height()));
  if (delta0.channels() != 1)
    return invalid("view 0's δ map has " + std::to_string(delta0.channels()) +
                   " channels, it must have 1");
  STEREOCAST_ASSIGN_OR_RETURN(const double depth, median_depth(view0, delta0));

  // View 0's camera frame (right, down, forward) goes onto the screen's (ĥ, v̂, n̂), both
  // made exactly orthonormal so that R is a rotation.
  const Vec3 forward = view0.optical_axis();
  const Vec3 camera_right = normalized(view0.U() - dot(view0.U(), forward) * forward);
  const Mat3 camera_frame = Mat3::from_columns(camera_right, cross(forward, camera_right), forward);
  const Vec3 normal = display.normal();
  const Vec3 screen_right = normalized(display.screen().right);
  const Mat3 screen_frame = Mat3::from_columns(screen_right, cross(normal, screen_right), normal);

  Placement placement;
  placement.R = screen_frame * camera_frame.transposed();
  placement.scale = display.viewer().nominal_distance_m / depth;
  if (!(placement.scale > 0) || !std::isfinite(placement.scale))
    return invalid("view 0's median depth " + to_text(depth) +
                   " gives no finite scale for the placement");
  placement.t = display.nominal_eye() - placement.scale * (placement.R * mean);
  return placement;
}

}  // namespace stereocast
