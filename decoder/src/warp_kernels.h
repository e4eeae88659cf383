// The reconstruction kernels behind warp_into(); internal to the decoder (tests and
// benchmarks reach them through the decoder's private include directory).
//
// The kernels are one traversal (OcclusionOrder::for_each_row / for_each_column) and one
// painting in occlusion order per reconstruction, over row kernels that exist twice: a plain
// definition (warp_points.cpp, warp_facets.cpp: point_target, splat boxes and facet vertices
// in double precision, no cell settled without the scalar rasteriser) and a fast twin
// (warp_*_fast.cpp: single precision, vectorised, compiled per CPU level), in the tables
// plain_row_kernels() and row_kernels() (row_kernels.h). tests/unit/test_warp_fast*.cpp checks
// the fast set's warps against the plain set's: points bit-identical, Jacobian splats and
// facets within the tolerance stated there; test_row_kernels checks every level's rows
// against the baseline's. The WarpKernels table below names the two sets.
//
// Each kernel paints `out`, already reset to the desired size (all holes), in `order`; the
// reset is a memset, cheaper at 1080p than tracking the painted pixels and clearing the rest
// afterwards. The warp of a sample is x̄' = A·x̄ + δ·e; along a row,
// A·x̄ = (A·(0, y, 1)) + x·A₀, computed from the column index rather than by repeated
// addition so that every sample is independent (no drift, no loop-carried dependency) at the
// same cost of one multiply-add per component.
#pragma once

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>

#include "fetch_backward.h"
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
  // warp_into_holes() kernels, painting only where `out` is a hole; null where the set has
  // none, and warp_into_holes() warps the whole view and copies it into the holes (its
  // definition).
  void (*points_into_holes)(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                            WarpedImage& out);
  void (*splats_into_holes)(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                            const WarpOptions& options, WarpedImage& out);
  // The backward colour fetch of view synthesis (fetch_backward.h).
  FetchBackward fetch_backward;
};

const WarpKernels& plain_warp_kernels();
const WarpKernels& fast_warp_kernels();
// The fast set, or the plain one when the build turned the fast paths off
// (STEREOCAST_FAST_PATHS=OFF).
const WarpKernels& active_warp_kernels();

// warp_into() with a chosen kernel set.
void warp_with(const WarpKernels& kernels, const Reference& reference, const View& desired,
               const WarpOptions& options, WarpedImage& out);
// warp_into_holes() with a chosen kernel set.
void warp_into_holes_with(const WarpKernels& kernels, const Reference& reference,
                          const View& desired, const WarpOptions& options, WarpedImage& out);

namespace plain {
// The rows of the plain table (fast::plain_row_kernels(), row_kernels.h).
void warp_point_row(const WarpPlan& plan, int y, const float* delta_row, int n, int W, int H,
                    std::int32_t* pixel, float* delta_prime);
void warp_splat_row(const WarpPlan& plan, int y, float max_half, const float* delta_row, int n,
                    int W, int H, std::int32_t* first, std::int32_t* columns, std::int32_t* rows,
                    float* delta_prime);
void warp_vertex_row(const WarpPlan& plan, int y, const float* delta_row, int n, int W, int H,
                     float* hx, float* hy, float* hw, float* u, float* v, float* delta_prime,
                     float* valid, float* u_ceil, float* u_floor, float* v_ceil, float* v_floor,
                     std::int32_t* point_targets);
void paint_points(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  WarpedImage& out);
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
void paint_points_into_holes(const Reference& ref, const WarpPlan& plan,
                             const OcclusionOrder& order, WarpedImage& out);
void paint_splats_into_holes(const Reference& ref, const WarpPlan& plan,
                             const OcclusionOrder& order, const WarpOptions& options,
                             WarpedImage& out);
void paint_facets(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out);
}  // namespace fast

// The warp of reference row y in single precision, x̄' = row + x·A₀ + δ·e (with A₁ for a
// splat's Jacobian): the row's constant A·(0, y, 1) is formed in double and rounded once; at
// 2000 px float puts u within about 1e-4 px. The single-precision kernels all warp through
// it, the point kernels (plain and fast) so that they agree bit for bit.
struct RowWarp {
  float rx, ry, rw, a0x, a0y, a0z, a1x, a1y, a1z, ex, ey, ez;
  RowWarp(const WarpPlan& plan, int y) {
    const Vec3 row = plan.A.col(1) * y + plan.A.col(2);
    rx = float(row.x), ry = float(row.y), rw = float(row.z);
    a0x = float(plan.A(0, 0)), a0y = float(plan.A(1, 0)), a0z = float(plan.A(2, 0));
    a1x = float(plan.A(0, 1)), a1y = float(plan.A(1, 1)), a1z = float(plan.A(2, 1));
    ex = float(plan.e.x), ey = float(plan.e.y), ez = float(plan.e.z);
  }
  // x̄' of sample x with reference δ d.
  void warp(int x, float d, float& hx, float& hy, float& hw) const {
    const float xf = float(x);
    hx = rx + xf * a0x + d * ex;
    hy = ry + xf * a0y + d * ey;
    hw = rw + xf * a0z + d * ez;
  }
};

// is_known_delta (finite and >= 0) without branches, for the vectorised loops: NaN fails
// both tests, +inf the second.
inline bool known_delta(float d) { return (d >= 0) & (d <= FLT_MAX); }

// The point splat of sample x: the definition the plain and the fast point kernels share
// (one inline function; the fast kernel's row loop vectorises it, sixteen samples to an
// AVX-512 register). The desired pixel index y'·W + x' it lands in (the pixel containing its
// warped position, floor(u + 0.5)), or −1 where δ is unknown, the point is not in front of
// the desired view (w' <= 0) or lands outside the image; δ' in `delta_prime`. Branch-free:
// on [0, W) truncation is floor, and lanes that do not paint convert 0.
inline std::int32_t point_target(const RowWarp& k, int x, float d, int W, int H,
                                 float& delta_prime) {
  float hx, hy, hw;
  k.warp(x, d, hx, hy, hw);
  const float inv_w = 1.0f / hw;
  const float tu = hx * inv_w + 0.5f, tv = hy * inv_w + 0.5f;
  const bool paints =
      known_delta(d) & (hw > 0) & (tu >= 0) & (tu < float(W)) & (tv >= 0) & (tv < float(H));
  const std::int32_t pu = std::int32_t(paints ? tu : 0.0f), pv = std::int32_t(paints ? tv : 0.0f);
  delta_prime = d * inv_w;
  return paints ? pv * W + pu : -1;
}

// A facet corner as the break rule sees it: its reference δ, its x̄' and its desired pixel
// position (u, v) = (x̄'₀/x̄'₂, x̄'₁/x̄'₂).
struct SurfaceCorner {
  float delta;
  double hx, hy, hw, u, v;
};

// The facet break rule (WarpOptions::break_relative_delta, break_parallax_px), one definition
// for the plain and the fast facet kernels: whether three corners are one surface. The
// parallax of a corner is how far it moves when its δ is replaced by the largest δ of the
// three: zero for a surface at one distance, large across a depth discontinuity. (The fast
// cell stage's clearly_one_surface is a sufficient condition for the first test, not a rule.)
inline bool one_surface(const SurfaceCorner (&t)[3], const WarpPlan& plan,
                        const WarpOptions& options) {
  const float d_max = std::max({t[0].delta, t[1].delta, t[2].delta});
  const float d_min = std::min({t[0].delta, t[1].delta, t[2].delta});
  if (!(d_max - d_min > options.break_relative_delta * d_max)) return true;
  for (const SurfaceCorner& m : t) {
    const double shift = d_max - m.delta;
    const double hw = m.hw + shift * plan.e.z;
    if (!(hw > 0)) return false;
    const double du = (m.hx + shift * plan.e.x) / hw - m.u;
    const double dv = (m.hy + shift * plan.e.y) / hw - m.v;
    if (std::max(std::abs(du), std::abs(dv)) > options.break_parallax_px) return false;
  }
  return true;
}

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

// A desired image's planes as raw pointers, for loops that paint many pixels: a byte store
// may alias anything, so pointers and sizes read through WarpedImage would be reloaded after
// every store.
struct PixelPlanes {
  std::uint8_t* colour;
  float* delta;
  std::uint8_t* holes;
  std::size_t width;
  explicit PixelPlanes(WarpedImage& out)
      : colour(out.colour.data()),
        delta(out.delta.data()),
        holes(out.holes.data()),
        width(std::size_t(out.colour.width())) {}
};

// Paints (px, py) with the colour and δ' of a triangle's corners interpolated at barycentric
// weights bary[i]·inv_area: the facet kernel's scalar rasteriser. Corners have `rgb` (3 bytes)
// and `delta_prime`.
template <typename Corners, typename Weights>
inline void paint_interpolated(const PixelPlanes& out, int px, int py, const Corners& vtx,
                               const Weights& bary, double inv_area) {
  double rgb[3] = {0, 0, 0};
  double delta_prime = 0;
  for (int i = 0; i < 3; ++i) {
    const double l = bary[i] * inv_area;
    for (int c = 0; c < 3; ++c) rgb[c] += l * vtx[i]->rgb[c];
    delta_prime += l * vtx[i]->delta_prime;
  }
  const std::size_t pixel = std::size_t(py) * out.width + std::size_t(px);
  for (int c = 0; c < 3; ++c)
    out.colour[3 * pixel + c] = static_cast<std::uint8_t>(std::clamp(rgb[c] + 0.5, 0.0, 255.0));
  out.delta[pixel] = static_cast<float>(delta_prime);
  out.holes[pixel] = 0;
}

}  // namespace stereocast::detail
