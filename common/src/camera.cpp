#include "stereocast/camera.h"

#include <cmath>
#include <string>

namespace stereocast {

Result<View> View::from_p(const Vec3& C, const Mat3& P, int width, int height) {
  if (width <= 0 || height <= 0)
    return Status(
        ErrorCode::kInvalidArgument,
        "view size must be positive, got " + std::to_string(width) + "x" + std::to_string(height));
  if (!is_finite(C) || !P.is_finite())
    return Status(ErrorCode::kInvalidArgument, "view centre or P contains NaN or infinity");
  const std::optional<Mat3> P_inv = inverse(P);
  if (!P_inv)
    return Status(ErrorCode::kSingularCamera,
                  "P = [U|V|O] is singular: U, V and O must be linearly independent");
  if (P.determinant() <= 0)
    return Status(ErrorCode::kInvalidArgument,
                  "det [U|V|O] <= 0: the image plane lies behind the centre of projection "
                  "(x must grow right, y down, O point forward)");
  return View(C, P, *P_inv, width, height);
}

Result<View> View::from_uvo(const Vec3& C, const Vec3& U, const Vec3& V, const Vec3& O, int width,
                            int height) {
  return from_p(C, Mat3::from_columns(U, V, O), width, height);
}

Result<View> View::from_krc(const Mat3& K, const Mat3& R, const Vec3& C, int width, int height) {
  const std::optional<Mat3> K_inv = inverse(K);
  if (!K_inv) return Status(ErrorCode::kSingularCamera, "intrinsics K are singular");
  // R must be a rotation: RᵀR = I and det R = +1, else P = Rᵀ·K⁻¹ does not mean δ = 1/Z.
  if (!R.is_finite() || max_abs_difference(R.transposed() * R, Mat3::identity()) > 1e-6 ||
      R.determinant() < 0)
    return Status(ErrorCode::kInvalidArgument, "R is not a rotation matrix (RᵀR != I or det < 0)");
  return from_p(C, R.transposed() * *K_inv, width, height);
}

Result<View> View::pinhole(int width, int height, double focal_px, const Vec3& C) {
  if (!(focal_px > 0) || !std::isfinite(focal_px))
    return Status(ErrorCode::kInvalidArgument, "focal length must be positive and finite");
  const Mat3 K = Mat3::from_rows({focal_px, 0, (width - 1) / 2.0},
                                 {0, focal_px, (height - 1) / 2.0}, {0, 0, 1});
  return from_krc(K, Mat3::identity(), C, width, height);
}

Vec3 View::optical_axis() const { return normalized(cross(U(), V())); }

View::Projection View::project(const Vec3& X) const {
  const Vec3 xh = P_inv_ * (X - C_);  // = (x, y, 1) / δ
  Projection p;
  p.in_front = xh.z > 0;
  if (xh.z != 0) {
    p.x = xh.x / xh.z;
    p.y = xh.y / xh.z;
    p.delta = 1.0 / xh.z;
  }
  return p;
}

double delta_from_disparity(const View& view, double disparity_px, double baseline) {
  return disparity_px * norm(view.U()) / baseline;
}

double delta_from_depth(const View& view, double x, double y, double depth) {
  return dot(view.ray(x, y), view.optical_axis()) / depth;
}

double delta_from_range(const View& view, double x, double y, double range) {
  return norm(view.ray(x, y)) / range;
}

}  // namespace stereocast
