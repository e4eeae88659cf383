// The reconstruction kernels behind warp_into(); internal to the decoder (tests and
// benchmarks reach them through the decoder's private include directory).
//
// Every kernel exists twice: a plain version that is the definition (warp_points.cpp,
// warp_facets.cpp), and a fast twin (warp_*_fast.cpp) that tests/unit/test_warp_fast*.cpp
// checks against it: points and facets bit-identical, Jacobian splats (single precision in
// the fast kernel) within the tolerance stated there. A table of the three picks one set, as
// dav1d picks its DSP functions.
//
// Each kernel paints `out`, already reset to the desired size (all holes), in `order`; the
// reset is a memset, cheaper at 1080p than tracking the painted pixels and clearing the rest
// afterwards. The warp of a sample is x̄' = A·x̄ + δ·e; along a row,
// A·x̄ = (A·(0, y, 1)) + x·A₀, computed from the column index rather than by repeated
// addition so that every sample is independent (no drift, no loop-carried dependency) at the
// same cost of one multiply-add per component.
#pragma once

#include <algorithm>

#include "stereocast/warp.h"

namespace stereocast::detail {

struct WarpKernels {
  const char* name;
  void (*points)(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                 WarpedImage& out);
  void (*splats)(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                 const WarpOptions& options, WarpedImage& out);
  // `order` is the facet order; the kernel derives the pixel order for its point pass.
  void (*facets)(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                 const WarpOptions& options, WarpedImage& out);
};

const WarpKernels& plain_warp_kernels();
const WarpKernels& fast_warp_kernels();
// The fast set, or the plain one when the build turned the fast paths off
// (STEREOCAST_FAST_PATHS=OFF).
const WarpKernels& active_warp_kernels();

// warp_into() with a chosen kernel set.
void warp_with(const WarpKernels& kernels, const Reference& reference, const View& desired,
               const WarpOptions& options, WarpedImage& out);

namespace plain {
void paint_points(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  WarpedImage& out);
// paint_points restricted to the desired pixels where `allowed` is 1.
void paint_points_into_holes(const Reference& ref, const WarpPlan& plan,
                             const OcclusionOrder& order, const Mask& allowed, WarpedImage& out);
void paint_splats(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out);
void paint_facets(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out);
}  // namespace plain

namespace fast {
void paint_points(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  WarpedImage& out);
void paint_splats(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out);
void paint_facets(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out);
}  // namespace fast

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

// Paints (px, py) with the colour and δ' of a triangle's corners interpolated at barycentric
// weights bary[i]·inv_area. One definition for the plain and the fast facet kernels, so that
// they agree bit for bit. Corners have `rgb` (3 bytes) and `delta_prime`.
template <typename Corners, typename Weights>
inline void paint_interpolated(WarpedImage& out, int px, int py, const Corners& vtx,
                               const Weights& bary, double inv_area) {
  double rgb[3] = {0, 0, 0};
  double delta_prime = 0;
  for (int i = 0; i < 3; ++i) {
    const double l = bary[i] * inv_area;
    for (int c = 0; c < 3; ++c) rgb[c] += l * vtx[i]->rgb[c];
    delta_prime += l * vtx[i]->delta_prime;
  }
  std::uint8_t rgb8[3];
  for (int c = 0; c < 3; ++c) rgb8[c] = static_cast<std::uint8_t>(std::clamp(rgb[c] + 0.5, 0.0, 255.0));
  paint_pixel(out, px, py, rgb8, static_cast<float>(delta_prime));
}

}  // namespace stereocast::detail
