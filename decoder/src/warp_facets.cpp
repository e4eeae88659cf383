// Facet reconstruction: each 2x2 neighbourhood of reference samples is two triangles,
// rasterised in the desired view in occlusion-compatible order, and left out where its
// corners are not one surface (a "rubber sheet" would join foreground to background).
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "warp_kernels.h"

namespace stereocast::detail::plain {
namespace {

struct MeshVertex {
  double hx, hy, hw;  // x̄' (homogeneous)
  double u, v;        // desired pixel coordinates
  float delta;        // reference δ
  float delta_prime;  // δ / w'
  const std::uint8_t* rgb;
  bool valid;  // δ known and w' > 0
};

// Two warped reference rows: cell row j needs rows j and j + 1, and consecutive cell rows of a
// run share one, so each reference row is warped about once.
class WarpedRowCache {
 public:
  WarpedRowCache(const Reference& ref, const WarpPlan& plan)
      : ref_(ref), plan_(plan), rows_{-1, -1} {
    for (auto& b : buffers_) b.resize(ref.view().width());
  }
  const std::vector<MeshVertex>& row(int y, int keep) {
    for (int i = 0; i < 2; ++i)
      if (rows_[i] == y) return buffers_[i];
    const int slot = rows_[0] == keep ? 1 : 0;
    warp_row(y, buffers_[slot]);
    rows_[slot] = y;
    return buffers_[slot];
  }

 private:
  void warp_row(int y, std::vector<MeshVertex>& out) const {
    const Vec3 rt = plan_.A.col(1) * y + plan_.A.col(2);
    const float* delta_row = ref_.delta().row(y);
    const std::uint8_t* colour_row = ref_.colour().row(y);
    for (int x = 0; x < static_cast<int>(out.size()); ++x) {
      MeshVertex& m = out[x];
      const float d = delta_row[x];
      m.delta = d;
      m.rgb = colour_row + 3 * x;
      m.hx = rt.x + x * plan_.A(0, 0) + d * plan_.e.x;
      m.hy = rt.y + x * plan_.A(1, 0) + d * plan_.e.y;
      m.hw = rt.z + x * plan_.A(2, 0) + d * plan_.e.z;
      m.valid = is_known_delta(d) && m.hw > 0;
      if (!m.valid) continue;
      const double inv_w = 1.0 / m.hw;
      m.u = m.hx * inv_w;
      m.v = m.hy * inv_w;
      m.delta_prime = static_cast<float>(d * inv_w);
    }
  }
  const Reference& ref_;
  const WarpPlan& plan_;
  std::array<int, 2> rows_;
  std::array<std::vector<MeshVertex>, 2> buffers_;
};

// The break rule (warp_kernels.h) on three mesh vertices.
bool one_surface(const std::array<const MeshVertex*, 3>& t, const WarpPlan& plan,
                 const WarpOptions& options) {
  const SurfaceCorner corners[3] = {{t[0]->delta, t[0]->hx, t[0]->hy, t[0]->hw, t[0]->u, t[0]->v},
                                    {t[1]->delta, t[1]->hx, t[1]->hy, t[1]->hw, t[1]->u, t[1]->v},
                                    {t[2]->delta, t[2]->hx, t[2]->hy, t[2]->hw, t[2]->u, t[2]->v}};
  return detail::one_surface(corners, plan, options);
}

struct Point2 {
  double u, v;
};

// The edge function of a→b at p, evaluated with the endpoints in a canonical order so that
// the two triangles sharing an edge compute bit-identical values of opposite sign: pixels on
// a shared edge then belong to exactly one of them (no cracks, no double painting).
inline double edge_function(Point2 a, Point2 b, Point2 p, bool& owns_ties) {
  const bool swapped = (b.v < a.v) || (b.v == a.v && b.u < a.u);
  if (swapped) std::swap(a, b);
  const double e = (b.u - a.u) * (p.v - a.v) - (b.v - a.v) * (p.u - a.u);
  owns_ties = swapped;  // exactly one of the two orientations of an edge owns its pixels
  return swapped ? -e : e;
}

void rasterise_triangle(const std::array<const MeshVertex*, 3>& t, WarpedImage& out) {
  std::array<Point2, 3> p{{{t[0]->u, t[0]->v}, {t[1]->u, t[1]->v}, {t[2]->u, t[2]->v}}};
  std::array<const MeshVertex*, 3> vtx = t;
  bool unused;
  double area = edge_function(p[0], p[1], p[2], unused);
  if (area == 0) return;
  if (area < 0) {  // a folded or mirrored triangle: same pixels, consistent orientation
    std::swap(p[1], p[2]);
    std::swap(vtx[1], vtx[2]);
    area = -area;
  }
  const int W = out.colour.width(), H = out.colour.height();
  const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({p[0].u, p[1].u, p[2].u}))));
  const int x1 = std::min(W - 1, static_cast<int>(std::floor(std::max({p[0].u, p[1].u, p[2].u}))));
  const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({p[0].v, p[1].v, p[2].v}))));
  const int y1 = std::min(H - 1, static_cast<int>(std::floor(std::max({p[0].v, p[1].v, p[2].v}))));
  const double inv_area = 1.0 / area;
  for (int py = y0; py <= y1; ++py) {
    for (int px = x0; px <= x1; ++px) {
      const Point2 q{static_cast<double>(px), static_cast<double>(py)};
      std::array<double, 3> bary;
      bool inside = true;
      for (int i = 0; i < 3 && inside; ++i) {
        bool owns_ties;
        // bary[i] weighs vertex i: the edge opposite it.
        bary[i] = edge_function(p[(i + 1) % 3], p[(i + 2) % 3], q, owns_ties);
        inside = bary[i] > 0 || (bary[i] == 0 && owns_ties);
      }
      if (!inside) continue;
      paint_interpolated(out, px, py, vtx, bary, inv_area);
    }
  }
}

bool small_enough(const std::array<const MeshVertex*, 3>& t, double max_extent) {
  const auto [u_lo, u_hi] = std::minmax({t[0]->u, t[1]->u, t[2]->u});
  const auto [v_lo, v_hi] = std::minmax({t[0]->v, t[1]->v, t[2]->v});
  return u_hi - u_lo <= max_extent && v_hi - v_lo <= max_extent;
}

}  // namespace

void paint_facets(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out) {
  WarpedRowCache cache(ref, plan);
  order.for_each_row([&](int j) {
    const std::vector<MeshVertex>& top = cache.row(j, j + 1);
    const std::vector<MeshVertex>& bottom = cache.row(j + 1, j);
    order.for_each_column([&](int i) {
      const MeshVertex* q00 = &top[i];
      const MeshVertex* q10 = &top[i + 1];
      const MeshVertex* q01 = &bottom[i];
      const MeshVertex* q11 = &bottom[i + 1];
      // The quad split along its (0,0)-(1,1) diagonal; each half is kept or broken alone.
      for (const std::array<const MeshVertex*, 3>& tri :
           {std::array{q00, q10, q11}, std::array{q00, q11, q01}}) {
        if (!tri[0]->valid || !tri[1]->valid || !tri[2]->valid) continue;
        if (!small_enough(tri, options.max_facet_extent_px)) continue;
        if (!one_surface(tri, plan, options)) continue;
        rasterise_triangle(tri, out);
      }
    });
  });
  // Samples that no drawn triangle reached still carry a point sample: those on the image
  // border (pixel centres on the mesh's outer edge) and those beside broken facets. They
  // only fill what the mesh left empty, in occlusion-compatible order among themselves.
  Mask left_empty = out.holes;
  paint_points_into_holes(
      ref, plan, OcclusionOrder::for_pixels(plan.epipole, ref.view().width(), ref.view().height()),
      left_empty, out);
}

}  // namespace stereocast::detail::plain
