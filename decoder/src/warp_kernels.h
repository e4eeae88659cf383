// The reconstruction kernels behind warp_into(); internal to the decoder.
//
// Each paints `out` (already reset to the desired size, all holes) in `order`. The warp of a
// sample is x̄' = A·x̄ + δ·e; along a row, A·x̄ = (A·(0, y, 1)) + x·A₀, computed from the
// column index rather than by repeated addition so that every sample is independent (no
// drift, no loop-carried dependency) at the same cost of one multiply-add per component.
#pragma once

#include "stereocast/warp.h"

namespace stereocast::detail {

void paint_points(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  WarpedImage& out);
// paint_points restricted to the desired pixels where `allowed` is 1.
void paint_points_into_holes(const Reference& ref, const WarpPlan& plan,
                             const OcclusionOrder& order, const Mask& allowed, WarpedImage& out);
void paint_splats(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out);
void paint_facets(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out);

// Writes one desired pixel: colour from `rgb`, δ', and marks it covered.
inline void paint_pixel(WarpedImage& out, int px, int py, const std::uint8_t* rgb,
                        float delta_prime) {
  std::uint8_t* c = &out.colour.at(px, py);
  c[0] = rgb[0];
  c[1] = rgb[1];
  c[2] = rgb[2];
  out.delta.at(px, py) = delta_prime;
  out.holes.at(px, py) = 0;
}

}  // namespace stereocast::detail
