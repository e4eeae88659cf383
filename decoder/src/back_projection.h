// A reference seen from a desired view: where a desired pixel's surface lies in the
// reference, and whether the reference sees that surface or something in front of it.
#pragma once

#include "stereocast/warp.h"

namespace stereocast::detail {

class BackProjection {
 public:
  BackProjection(const Reference& reference, const View& desired)
      : reference_(&reference),
        to_reference_(WarpPlan::create(desired, reference.view())),
        from_reference_(WarpPlan::create(reference.view(), desired)) {}

  const Reference& reference() const { return *reference_; }

  // The reference pixel (u, v) showing the point of desired pixel (x, y) at δ' `delta_prime`;
  // false when that point is behind the reference or outside its image.
  bool locate(double x, double y, double delta_prime, double& u, double& v) const;

  // The reference's δ of that point (δ' / w, w its homogeneous depth in the reference).
  double reference_delta(double x, double y, double delta_prime) const {
    return delta_prime / to_reference_.warp(x, y, delta_prime).z;
  }

  // The reference's own δ at its sample nearest (u, v).
  float own_delta(double u, double v) const;

  // d(u, v)/dδ' at that point, reference pixels per unit of δ' (for steps of fixed parallax).
  double parallax_rate(double x, double y, double delta_prime) const;

  // Whether the reference, at (u, v) (located from desired pixel (x, y)), sees that point:
  // its own δ at the nearest sample, warped back, lands within `tolerance_px` of (x, y). An
  // occluder there lands far away; so does a surface the reference's δ puts elsewhere.
  bool sees(double x, double y, double u, double v, double tolerance_px) const;

 private:
  const Reference* reference_;
  WarpPlan to_reference_;    // desired pixel + δ' -> reference pixel
  WarpPlan from_reference_;  // reference pixel + δ -> desired pixel
};

}  // namespace stereocast::detail
