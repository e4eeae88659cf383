// The planar projection model of McMillan & Bishop and generalized disparity.
//
// A view is a centre of projection C and P = [U | V | O] (columns): pixel (x, y) sees along
// the ray d(x, y) = P · (x, y, 1)ᵀ = O + x·U + y·V. x grows to the right, y downward, integer
// coordinates are pixel centres. A scene point seen at pixel (x, y) is X = C + d(x, y) / δ,
// where δ is its generalized disparity (δ = 0 at infinity, larger is nearer).
//
// δ is tied to the scale of P: (P, δ) and (s·P, s·δ) describe the same points for s > 0.
// A view's P and its δ map therefore always travel together.
#pragma once

#include "stereocast/geometry.h"
#include "stereocast/status.h"

namespace stereocast {

class View {
 public:
  // A view from its centre and P = [U | V | O]. Fails (kSingularCamera) if P is singular and
  // (kInvalidArgument) if anything is not finite, the size is not positive, or det P <= 0
  // (the image plane would lie behind C, which flips the sign of δ).
  static Result<View> from_uvo(const Vec3& C, const Vec3& U, const Vec3& V, const Vec3& O,
                               int width, int height);
  static Result<View> from_p(const Vec3& C, const Mat3& P, int width, int height);
  // A pinhole camera: intrinsics K, rotation R (world -> camera), centre C. P = Rᵀ·K⁻¹
  // exactly, so that δ = 1/Z with Z the depth along the optical axis.
  static Result<View> from_krc(const Mat3& K, const Mat3& R, const Vec3& C, int width, int height);
  // The default camera of stereocast: f = focal_px, principal point at the image centre
  // ((w-1)/2, (h-1)/2), R = I.
  static Result<View> pinhole(int width, int height, double focal_px, const Vec3& C);

  const Vec3& C() const { return C_; }
  const Mat3& P() const { return P_; }
  const Mat3& P_inverse() const { return P_inv_; }
  Vec3 U() const { return P_.col(0); }
  Vec3 V() const { return P_.col(1); }
  Vec3 O() const { return P_.col(2); }
  int width() const { return width_; }
  int height() const { return height_; }

  // d(x, y) = P · (x, y, 1)ᵀ.
  Vec3 ray(double x, double y) const { return P_ * Vec3{x, y, 1.0}; }
  // Unit optical axis n̂ = (U × V) / |U × V|: the direction the view looks along.
  Vec3 optical_axis() const;
  // The scene point seen at (x, y) with generalized disparity δ > 0.
  Vec3 point_at(double x, double y, double delta) const { return C_ + ray(x, y) / delta; }

  // Where X projects: (x, y) and its generalized disparity δ in this view. `in_front` is
  // false when X is on or behind the plane through C parallel to the image plane.
  struct Projection {
    double x = 0, y = 0, delta = 0;
    bool in_front = false;
  };
  Projection project(const Vec3& X) const;

 private:
  View(const Vec3& C, const Mat3& P, const Mat3& P_inv, int width, int height)
      : C_(C), P_(P), P_inv_(P_inv), width_(width), height_(height) {}
  Vec3 C_;
  Mat3 P_;
  Mat3 P_inv_;
  int width_ = 0, height_ = 0;
};

// Generalized disparity from other measures of distance, for the pixel (x, y) of `view`.
//
// Classic disparity D (pixels) between this view and a second one whose centre is
// `baseline` away along this view's U direction, with the same P (a rectified pair):
// δ = D·|U| / baseline. For the canonical P = Rᵀ·K⁻¹ this is δ = D / (f·b).
double delta_from_disparity(const View& view, double disparity_px, double baseline);
// Depth Z along the optical axis: δ = (d · n̂) / Z.
double delta_from_depth(const View& view, double x, double y, double depth);
// Range r = |X − C|: δ = |d| / r.
double delta_from_range(const View& view, double x, double y, double range);

}  // namespace stereocast
