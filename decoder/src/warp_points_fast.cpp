// Point samples and Jacobian splats, fast twins of warp_points.cpp: points bit-identical
// (both use point_target), splats in single precision against plain's double, within the
// tolerance test_warp_fast.cpp states.
//
// Each reference row is done in two passes. The first warps the whole row in memory order
// with no branches, so the compiler vectorises it, one reciprocal per sample, giving each
// sample's target in the desired image. The second paints the targets in the row's
// occlusion-compatible column order, which is all the painter's algorithm needs (the rows are
// visited in order by the caller's loop).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "row_kernels.h"

namespace stereocast::detail::fast {
namespace {

struct PointTargets {
  std::vector<std::int32_t> pixel;  // desired pixel index y'·W + x', or −1
  std::vector<float> delta_prime;
};

// point_target for every sample of the row, in memory order.
STEREOCAST_ROW_BODY
void warp_point_row_body(const WarpPlan& plan, int y, const float* __restrict delta_row, int n,
                         int W, int H, std::int32_t* __restrict pixel,
                         float* __restrict delta_prime) {
  const RowWarp k(plan, y);
  STEREOCAST_ROW_LOOP_IVDEP
  for (int x = 0; x < n; ++x) {
    float dp;
    pixel[x] = point_target(k, x, delta_row[x], W, H, dp);
    delta_prime[x] = dp;
  }
}

// The desired image's planes as raw pointers, held in registers by the painting loops: a
// byte store may alias anything, so pointers read through WarpedImage would be reloaded
// after every pixel. kIntoHoles: for warp_into_holes(), paint only pixels that were holes
// before this warp; one it paints is marked 2 (still open to this warp's later samples, as
// painter's order needs, but no longer a hole) and finish_hole_painting() turns the 2s to 0.
template <bool kIntoHoles>
struct Planes {
  std::uint8_t* colour;
  float* delta;
  std::uint8_t* holes;
  explicit Planes(WarpedImage& out)
      : colour(out.colour.data()), delta(out.delta.data()), holes(out.holes.data()) {}
  // One three-byte copy: the source (a reference) and the image never overlap, which
  // memcpy states.
  void paint(std::size_t pixel, const std::uint8_t* rgb, float dp) const {
    if (kIntoHoles && holes[pixel] == 0) return;
    std::memcpy(colour + 3 * pixel, rgb, 3);
    mark(pixel, dp);
  }
  // The same with the colour already loaded: a three-byte copy compiles to load 2, store 2,
  // load 1, store 1, and the last load then waits on the store before it wherever the two
  // addresses look alike to the CPU's alias check (a reference and an image of one size,
  // under a warp that moves little). Where the loop has registers to spare (the point
  // kernel's), loading first measured 20-30% faster; in the splat loop it measured slower.
  void paint(std::size_t pixel, std::uint16_t red_green, std::uint8_t blue, float dp) const {
    if (kIntoHoles && holes[pixel] == 0) return;
    std::uint8_t* const c = colour + 3 * pixel;
    std::memcpy(c, &red_green, 2);
    c[2] = blue;
    mark(pixel, dp);
  }

 private:
  void mark(std::size_t pixel, float dp) const {
    delta[pixel] = dp;
    holes[pixel] = kIntoHoles ? 2 : 0;
  }
};
using PaintPlanes = Planes<false>;
using HolePaintPlanes = Planes<true>;

// A pixel's colour loaded for Planes::paint(pixel, red_green, blue, dp).
inline std::uint16_t red_green_of(const std::uint8_t* rgb) {
  std::uint16_t value;
  std::memcpy(&value, rgb, 2);
  return value;
}

struct SplatBoxes {
  std::vector<std::int32_t> first;          // desired pixel index of the box's top-left, or −1
  std::vector<std::int32_t> columns, rows;  // the box's size in pixels
  std::vector<float> delta_prime;
};

// plain::paint_splats' box and δ' for every sample of the row, in single precision: twice
// the lanes of the double arithmetic, and float to int32 conversions of the same width.
// Against the double plain kernel a box edge moves only where u ± half is within float
// rounding (about 1e-4 px at 2000 px) of a pixel centre, and δ' differs in its last bits;
// test_warp_fast states the tolerance.
STEREOCAST_ROW_BODY
void warp_splat_row_body(const WarpPlan& plan, int y, float max_half,
                         const float* __restrict delta_row, int n, int W, int H,
                         std::int32_t* __restrict first, std::int32_t* __restrict columns,
                         std::int32_t* __restrict rows, float* __restrict delta_prime) {
  const RowWarp k(plan, y);
  STEREOCAST_ROW_LOOP_IVDEP
  for (int x = 0; x < n; ++x) {
    const float d = delta_row[x];
    float hx, hy, hw;
    k.warp(x, d, hx, hy, hw);
    const float inv_w = 1.0f / hw;
    const float u = hx * inv_w, v = hy * inv_w;
    // The local Jacobian at constant δ: its image of the unit footprint bounds the box.
    const float du_dx = (k.a0x - u * k.a0z) * inv_w, du_dy = (k.a1x - u * k.a1z) * inv_w;
    const float dv_dx = (k.a0y - v * k.a0z) * inv_w, dv_dy = (k.a1y - v * k.a1z) * inv_w;
    const float su = std::abs(du_dx) + std::abs(du_dy), sv = std::abs(dv_dx) + std::abs(dv_dy);
    const float hu = 0.5f * (1.0f < su ? su : 1.0f), hv = 0.5f * (1.0f < sv ? sv : 1.0f);
    const float half_u = hu < max_half ? hu : max_half, half_v = hv < max_half ? hv : max_half;
    std::int32_t u_lo, u_hi, v_lo, v_hi;
    covered_span(u, half_u, W, u_lo, u_hi);
    covered_span(v, half_v, H, v_lo, v_hi);
    const bool paints = known_delta(d) & (hw > 0) & (u_lo <= u_hi) & (v_lo <= v_hi);
    first[x] = paints ? v_lo * W + u_lo : -1;
    columns[x] = paints ? u_hi - u_lo + 1 : 0;
    rows[x] = paints ? v_hi - v_lo + 1 : 0;
    delta_prime[x] = d * inv_w;
  }
}

}  // namespace

namespace {

// A row's point targets, in its column order. Out of line, so that the loop has the
// registers to itself: inlined into the row loop, its values were spilled to the stack and
// reloaded around every pixel.
template <typename Planes>
#if defined(__GNUC__)
__attribute__((noinline))
#endif
void paint_point_row(const Planes& planes, const OcclusionOrder& order, const std::int32_t* pixel,
                     const float* delta_prime, const std::uint8_t* colour_row) {
  const Planes p = planes;
  order.for_each_column([&](int x) {
    const std::int32_t target = pixel[x];
    if (target < 0) return;
    const std::uint8_t* rgb = colour_row + 3 * x;
    p.paint(static_cast<std::size_t>(target), red_green_of(rgb), rgb[2], delta_prime[x]);
  });
}

template <typename Planes>
void paint_point_targets(const RowKernels& kernels, const Reference& ref, const WarpPlan& plan,
                         const OcclusionOrder& order, WarpedImage& out) {
  thread_local PointTargets targets;
  const int n = ref.view().width(), W = out.colour.width(), H = out.colour.height();
  std::int32_t* const pixel = thread_buffer(targets.pixel, n);
  float* const delta_prime = thread_buffer(targets.delta_prime, n);
  const Planes planes(out);
  order.for_each_row([&](int y) {
    kernels.warp_point_row(plan, y, ref.delta().row(y), n, W, H, pixel, delta_prime);
    paint_point_row(planes, order, pixel, delta_prime, ref.colour().row(y));
  });
}

// A row's splat boxes, in its column order (inlined: out of line, as paint_point_row, it
// measured slower).
template <typename Planes>
inline void paint_splat_row(const Planes& planes, const OcclusionOrder& order, int W,
                            const std::int32_t* first, const std::int32_t* columns,
                            const std::int32_t* box_rows, const float* delta_prime,
                            const std::uint8_t* colour_row) {
  const Planes p = planes;
  order.for_each_column([&](int x) {
    const std::int32_t top_left = first[x];
    if (top_left < 0) return;
    const std::uint8_t* rgb = colour_row + 3 * x;
    const float dp = delta_prime[x];
    const int box_w = columns[x], box_h = box_rows[x];
    if ((box_w == 1) & (box_h == 1)) {  // most splats near unit magnification
      p.paint(static_cast<std::size_t>(top_left), rgb, dp);
      return;
    }
    for (int r = 0; r < box_h; ++r) {
      const std::size_t line = static_cast<std::size_t>(top_left) + static_cast<std::size_t>(r) * W;
      for (int c = 0; c < box_w; ++c) p.paint(line + c, rgb, dp);
    }
  });
}

template <typename Planes>
void paint_splat_boxes(const RowKernels& kernels, const Reference& ref, const WarpPlan& plan,
                       const OcclusionOrder& order, const WarpOptions& options, WarpedImage& out) {
  thread_local SplatBoxes boxes;
  const int n = ref.view().width(), W = out.colour.width(), H = out.colour.height();
  std::int32_t* const first = thread_buffer(boxes.first, n);
  std::int32_t* const columns = thread_buffer(boxes.columns, n);
  std::int32_t* const box_rows = thread_buffer(boxes.rows, n);
  float* const delta_prime = thread_buffer(boxes.delta_prime, n);
  const Planes planes(out);
  const float max_half = float(std::min(0.5 * std::max(1.0, options.max_splat_px), 1e30));
  order.for_each_row([&](int y) {
    kernels.warp_splat_row(plan, y, max_half, ref.delta().row(y), n, W, H, first, columns, box_rows,
                           delta_prime);
    paint_splat_row(planes, order, W, first, columns, box_rows, delta_prime, ref.colour().row(y));
  });
}

}  // namespace

void paint_points(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  WarpedImage& out) {
  paint_point_targets<PaintPlanes>(row_kernels(), ref, plan, order, out);
}

void paint_splats(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out) {
  paint_splat_boxes<PaintPlanes>(row_kernels(), ref, plan, order, options, out);
}

void paint_points_into_holes(const Reference& ref, const WarpPlan& plan,
                             const OcclusionOrder& order, WarpedImage& out) {
  paint_point_targets<HolePaintPlanes>(row_kernels(), ref, plan, order, out);
  finish_hole_painting(out);
}

void paint_splats_into_holes(const Reference& ref, const WarpPlan& plan,
                             const OcclusionOrder& order, const WarpOptions& options,
                             WarpedImage& out) {
  paint_splat_boxes<HolePaintPlanes>(row_kernels(), ref, plan, order, options, out);
  finish_hole_painting(out);
}

}  // namespace stereocast::detail::fast

namespace stereocast::detail::plain {

// The plain set paints as the fast one does, from its own rows (plain_row_kernels()).
void paint_points(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  WarpedImage& out) {
  fast::paint_point_targets<fast::PaintPlanes>(fast::plain_row_kernels(), ref, plan, order, out);
}

void paint_splats(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out) {
  fast::paint_splat_boxes<fast::PaintPlanes>(fast::plain_row_kernels(), ref, plan, order, options,
                                             out);
}

}  // namespace stereocast::detail::plain

namespace stereocast::detail::fast {

void init_point_row_kernels(RowKernels& table, CpuLevel level) {
  STEREOCAST_FILL_ROW_KERNEL(table, warp_point_row, level);
  STEREOCAST_FILL_ROW_KERNEL(table, warp_splat_row, level);
}

void finish_hole_painting(WarpedImage& out) {
  std::uint8_t* const holes = out.holes.data();
  const std::size_t count = out.holes.size();             // a local: the byte stores could alias it
  for (std::size_t i = 0; i < count; ++i) holes[i] &= 1;  // 2 (painted) -> 0
}

}  // namespace stereocast::detail::fast
