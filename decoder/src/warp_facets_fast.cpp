// Facet reconstruction, the fast twin of warp_facets.cpp (bit-identical output).
//
// What it does differently, none of which changes a painted value:
//  - each reference row is warped once into structure-of-arrays buffers by branch-free,
//    vectorised loops, which also keep every vertex's pixel-centre bounds (ceil/floor of
//    u and v) and its point-sample target for the final point pass;
//  - a whole row of cells is first settled by a vectorised stage (warp_facet_cells_fast.cpp):
//    a cell that bounds one pixel centre, is one surface and has no tie gets that pixel's
//    value there; the ordered pass then only stores it. The others (about 5% of the cells
//    in the benchmark scene) are painted here by the scalar twin of plain's rasteriser, with
//    a cell that bounds no pixel centre skipped before any triangle test and each drawn
//    triangle's edges put in canonical order once, not per pixel;
//  - the point pass into what the mesh left empty reuses the stored targets instead of
//    warping every sample again, and looks only at targets that are holes.
#include <algorithm>
#include <cmath>

#include "warp_facet_cells_fast.h"
#include "warp_rows_fast.h"

namespace stereocast::detail::fast {
namespace {

constexpr double kNoLow = 1 << 29, kNoHigh = -(1 << 29);  // bounds of an invalid vertex

struct VertexRow;

// A warped sample gathered for the scalar cell painter.
struct Corner {
  double u, v;                                   // desired pixel coordinates
  float delta, delta_prime;                      // reference δ and δ / w'
  std::int32_t u_ceil, u_floor, v_ceil, v_floor; // see VertexRow
  const std::uint8_t* rgb;
  const VertexRow* row;  // where x̄' is kept, for the rare one_surface test that needs it
  int x;
};

// One warped reference row, structure of arrays (written by the vectorised loops), then
// gathered into Corners for the cells.
struct VertexRow {
  int y = -1;
  const std::uint8_t* rgb = nullptr;
  std::vector<double> hx, hy, hw, u, v;
  const float* delta = nullptr;  // the reference's δ row
  std::vector<float> delta_prime;
  // ceil/floor of the clamped u and v (integer-valued); kNoLow/kNoHigh when invalid, so
  // that an invalid corner never widens a bounding box.
  std::vector<double> u_ceil, u_floor, v_ceil, v_floor;
  std::vector<double> valid;         // 1 when δ is known and w' > 0, else 0
  std::vector<double> point_target;  // plain::paint_points_into_holes' target index, or −1
  // Widened copies for the vectorised cell stage (settle_simple_cells).
  std::vector<double> delta_wide, delta_prime_wide, red, green, blue;
  VertexArrays arrays() const {
    return {u.data(),       v.data(),       delta_wide.data(), delta_prime_wide.data(),
            valid.data(),   u_ceil.data(),  u_floor.data(),    v_ceil.data(),
            v_floor.data(), red.data(),     green.data(),      blue.data()};
  }
  void resize(int n) {
    for (auto* b : {&delta_wide, &delta_prime_wide, &red, &green, &blue}) thread_buffer(*b, n);
    for (auto* b : {&hx, &hy, &hw, &u, &v, &u_ceil, &u_floor, &v_ceil, &v_floor, &valid,
                    &point_target})
      thread_buffer(*b, n);
    thread_buffer(delta_prime, n);
  }
};

// Invariant: hx..valid are plain's MeshVertex fields for sample (x, y) (same operations,
// same order). Outputs are parameters, not members, so that `__restrict` tells the
// vectoriser they do not overlap.
STEREOCAST_ROW_LOOP
void warp_vertex_positions(const WarpPlan& plan, int y, const float* __restrict delta_row,
                           int n, double* __restrict hx_out, double* __restrict hy_out,
                           double* __restrict hw_out, double* __restrict u_out,
                           double* __restrict v_out, float* __restrict delta_prime_out,
                           double* __restrict valid_out, double* __restrict delta_wide_out,
                           double* __restrict delta_prime_wide_out) {
  const Vec3 rt = plan.A.col(1) * y + plan.A.col(2);
  const double a00 = plan.A(0, 0), a10 = plan.A(1, 0), a20 = plan.A(2, 0);
  const double ex = plan.e.x, ey = plan.e.y, ez = plan.e.z;
  for (int x = 0; x < n; ++x) {
    const double d = delta_row[x], xd = x;
    const double hx = rt.x + xd * a00 + d * ex;
    const double hy = rt.y + xd * a10 + d * ey;
    const double hw = rt.z + xd * a20 + d * ez;
    const double inv_w = 1.0 / hw;
    hx_out[x] = hx;
    hy_out[x] = hy;
    hw_out[x] = hw;
    u_out[x] = hx * inv_w;
    v_out[x] = hy * inv_w;
    const float delta_prime = static_cast<float>(d * inv_w);
    delta_prime_out[x] = delta_prime;
    delta_prime_wide_out[x] = delta_prime;
    delta_wide_out[x] = d;
    valid_out[x] = known_delta(d) & (hw > 0) ? 1.0 : 0.0;
  }
}

// Invariant: the bounds are ceil/floor of u and v clamped to [−2, W + 1] (which changes no
// clipped box, see covered_span), kNoLow/kNoHigh for an invalid vertex; point_target[x] is
// where plain::paint_points_into_holes puts sample (x, y), or −1.
STEREOCAST_ROW_LOOP
void vertex_bounds(const double* __restrict u, const double* __restrict v,
                   const double* __restrict valid, int n, double W, double H,
                   double* __restrict u_ceil, double* __restrict u_floor,
                   double* __restrict v_ceil, double* __restrict v_floor,
                   double* __restrict point_target) {
  for (int x = 0; x < n; ++x) {
    const bool ok = valid[x] > 0;
    const double uc = clamp_to(u[x], -2.0, W + 1.0), vc = clamp_to(v[x], -2.0, H + 1.0);
    const double uf = std::floor(uc), vf = std::floor(vc);
    u_floor[x] = ok ? uf : kNoHigh;
    v_floor[x] = ok ? vf : kNoHigh;
    u_ceil[x] = ok ? (uc > uf ? uf + 1.0 : uf) : kNoLow;
    v_ceil[x] = ok ? (vc > vf ? vf + 1.0 : vf) : kNoLow;
    double u_lo, u_hi, v_lo, v_hi;
    covered_span(u[x], 0.5, W, u_lo, u_hi);
    covered_span(v[x], 0.5, H, v_lo, v_hi);
    point_target[x] = ok & (u_lo <= u_hi) & (v_lo <= v_hi) ? v_lo * W + u_lo : -1.0;
  }
}

// The row's colours as doubles, and its point targets as the int32 the point pass reads.
STEREOCAST_ROW_LOOP
void widen_colours(const std::uint8_t* __restrict rgb, int n, double* __restrict red,
                   double* __restrict green, double* __restrict blue) {
  for (int x = 0; x < n; ++x) {
    red[x] = rgb[3 * x];
    green[x] = rgb[3 * x + 1];
    blue[x] = rgb[3 * x + 2];
  }
}

STEREOCAST_ROW_LOOP
void store_targets(const double* __restrict point_target, int n, std::int32_t* __restrict out) {
  for (int x = 0; x < n; ++x) out[x] = static_cast<std::int32_t>(point_target[x]);
}

void warp_vertex_row(const WarpPlan& plan, const float* delta_row, int n, int y, double W,
                     double H, VertexRow& r) {
  warp_vertex_positions(plan, y, delta_row, n, r.hx.data(), r.hy.data(), r.hw.data(),
                        r.u.data(), r.v.data(), r.delta_prime.data(), r.valid.data(),
                        r.delta_wide.data(), r.delta_prime_wide.data());
  vertex_bounds(r.u.data(), r.v.data(), r.valid.data(), n, W, H, r.u_ceil.data(),
                r.u_floor.data(), r.v_ceil.data(), r.v_floor.data(), r.point_target.data());
}

// plain's one_surface, for gathered corners.
bool one_surface(const Corner* const t[3], const WarpPlan& plan, const WarpOptions& options) {
  const float d_max = std::max({t[0]->delta, t[1]->delta, t[2]->delta});
  const float d_min = std::min({t[0]->delta, t[1]->delta, t[2]->delta});
  if (!(d_max - d_min > options.break_relative_delta * d_max)) return true;
  for (int k = 0; k < 3; ++k) {
    const Corner& m = *t[k];
    const double m_hx = m.row->hx[m.x], m_hy = m.row->hy[m.x], m_hw = m.row->hw[m.x];
    const double shift = d_max - m.delta;
    const double hw = m_hw + shift * plan.e.z;
    if (!(hw > 0)) return false;
    const double du = (m_hx + shift * plan.e.x) / hw - m.u;
    const double dv = (m_hy + shift * plan.e.y) / hw - m.v;
    if (std::max(std::abs(du), std::abs(dv)) > options.break_parallax_px) return false;
  }
  return true;
}

bool small_enough(const Corner* const t[3], double max_extent) {
  const auto [u_lo, u_hi] = std::minmax({t[0]->u, t[1]->u, t[2]->u});
  const auto [v_lo, v_hi] = std::minmax({t[0]->v, t[1]->v, t[2]->v});
  return u_hi - u_lo <= max_extent && v_hi - v_lo <= max_extent;
}

// plain's edge_function of a→b with the endpoints put in canonical order once: value(p) is
// bit-identical to it for every p, and `owns_ties` is its tie flag.
struct CanonicalEdge {
  double au, av, du, dv;
  bool owns_ties;
  // Selects, not branches: which endpoint comes first is as good as random from cell to
  // cell (it follows noise in δ), so a branch here would be mispredicted half the time.
  CanonicalEdge(const Corner& a0, const Corner& b0) {
    const bool swapped = (b0.v < a0.v) | ((b0.v == a0.v) & (b0.u < a0.u));
    au = swapped ? b0.u : a0.u;
    av = swapped ? b0.v : a0.v;
    du = (swapped ? a0.u : b0.u) - au;
    dv = (swapped ? a0.v : b0.v) - av;
    owns_ties = swapped;
  }
  double value(double pu, double pv) const {
    const double e = du * (pv - av) - dv * (pu - au);
    return owns_ties ? -e : e;
  }
};

// plain's rasterise_triangle: the same pixels, the same interpolated values.
void rasterise_triangle(const Corner* const t[3], WarpedImage& out) {
  const Corner* vtx[3] = {t[0], t[1], t[2]};
  double area = CanonicalEdge(*vtx[0], *vtx[1]).value(vtx[2]->u, vtx[2]->v);
  if (area == 0) return;
  if (area < 0) {  // a folded or mirrored triangle: same pixels, consistent orientation
    std::swap(vtx[1], vtx[2]);
    area = -area;
  }
  const int W = out.colour.width(), H = out.colour.height();
  const auto lowest = [&](std::int32_t Corner::*bound) {
    return std::min({vtx[0]->*bound, vtx[1]->*bound, vtx[2]->*bound});
  };
  const auto highest = [&](std::int32_t Corner::*bound) {
    return std::max({vtx[0]->*bound, vtx[1]->*bound, vtx[2]->*bound});
  };
  const int x0 = std::max(0, lowest(&Corner::u_ceil)), x1 = std::min(W - 1, highest(&Corner::u_floor));
  const int y0 = std::max(0, lowest(&Corner::v_ceil)), y1 = std::min(H - 1, highest(&Corner::v_floor));
  const double inv_area = 1.0 / area;
  // Edge k is opposite vertex k, its value weighs that vertex.
  const CanonicalEdge edge[3] = {{*vtx[1], *vtx[2]}, {*vtx[2], *vtx[0]}, {*vtx[0], *vtx[1]}};
  for (int py = y0; py <= y1; ++py) {
    for (int px = x0; px <= x1; ++px) {
      double bary[3];
      bool inside = true;
      for (int i = 0; i < 3; ++i) {
        bary[i] = edge[i].value(px, py);
        inside &= (bary[i] > 0) | ((bary[i] == 0) & edge[i].owns_ties);
      }
      if (!inside) continue;
      paint_interpolated(out, px, py, vtx, bary, inv_area);
    }
  }
}

Corner corner(const VertexRow& r, int x) {
  return {r.u[x],
          r.v[x],
          r.delta[x],
          r.delta_prime[x],
          static_cast<std::int32_t>(r.u_ceil[x]),
          static_cast<std::int32_t>(r.u_floor[x]),
          static_cast<std::int32_t>(r.v_ceil[x]),
          static_cast<std::int32_t>(r.v_floor[x]),
          r.rgb + 3 * x,
          &r,
          x};
}

// Whether the cell's valid corners bound a pixel centre inside the image: if not, neither
// triangle can paint one.
bool bounds_a_pixel(const Corner* top, const Corner* bottom, int W, int H) {
  const int x0 = std::min({top[0].u_ceil, top[1].u_ceil, bottom[0].u_ceil, bottom[1].u_ceil});
  const int x1 = std::max({top[0].u_floor, top[1].u_floor, bottom[0].u_floor, bottom[1].u_floor});
  const int y0 = std::min({top[0].v_ceil, top[1].v_ceil, bottom[0].v_ceil, bottom[1].v_ceil});
  const int y1 = std::max({top[0].v_floor, top[1].v_floor, bottom[0].v_floor, bottom[1].v_floor});
  return (std::max(x0, 0) <= std::min(x1, W - 1)) & (std::max(y0, 0) <= std::min(y1, H - 1));
}

// A corner is valid (δ known, w' > 0) exactly when its bounds are not the invalid ones.
inline bool valid(const Corner& c) { return c.u_ceil != static_cast<std::int32_t>(kNoLow); }

void paint_cell(const Corner* top, const Corner* bottom, const WarpPlan& plan,
                const WarpOptions& options, WarpedImage& out) {
  const Corner *q00 = &top[0], *q10 = &top[1], *q01 = &bottom[0], *q11 = &bottom[1];
  // The quad split along its (0,0)-(1,1) diagonal; each half is kept or broken alone.
  const Corner* const halves[2][3] = {{q00, q10, q11}, {q00, q11, q01}};
  const bool halves_valid[2] = {valid(*q00) && valid(*q10) && valid(*q11),
                                valid(*q00) && valid(*q11) && valid(*q01)};
  for (int h = 0; h < 2; ++h) {
    if (!halves_valid[h]) continue;
    if (!small_enough(halves[h], options.max_facet_extent_px)) continue;
    if (!one_surface(halves[h], plan, options)) continue;
    rasterise_triangle(halves[h], out);
  }
}

// A cell the cell stage left to the scalar painter: gathered, then painted as plain does.
// Kept out of line: inlined, its many live values crowd the simple cells' store loop
// (paint_cell_row) out of registers.
#if defined(__GNUC__)
__attribute__((noinline))
#endif
void paint_complex_cell(const VertexRow& top, const VertexRow& bottom, int i,
                        const WarpPlan& plan, const WarpOptions& options, int W, int H,
                        WarpedImage& out) {
  const Corner t[2] = {corner(top, i), corner(top, i + 1)};
  const Corner b[2] = {corner(bottom, i), corner(bottom, i + 1)};
  if (bounds_a_pixel(t, b, W, H)) paint_cell(t, b, plan, options, out);
}

// The cell stage's results for one row of cells.
struct CellRow {
  std::vector<double> pixel, red, green, blue, delta_prime;
  CellResults resize(int cells) {
    return {thread_buffer(pixel, cells), thread_buffer(red, cells), thread_buffer(green, cells),
            thread_buffer(blue, cells), thread_buffer(delta_prime, cells)};
  }
};

// Paints the settled cells of one cell row in occlusion order. Everything is held in local
// pointers: a byte store may alias anything, so pointers read through structures would be
// reloaded after every pixel.
template <typename PaintComplex>
void paint_cell_row(const CellResults& results, const OcclusionOrder& order, WarpedImage& out,
                    PaintComplex&& paint_complex) {
  const double *const pixel = results.pixel, *const red = results.red;
  const double *const green = results.green, *const blue = results.blue;
  const double* const delta_prime = results.delta_prime;
  std::uint8_t* const colour = out.colour.data();
  float* const delta = out.delta.data();
  std::uint8_t* const holes = out.holes.data();
  for (const IndexRun& cols : order.columns)
    for (int i = cols.begin; i != cols.end; i += cols.step) {
      if (pixel[i] >= 0) {
        const std::size_t p = static_cast<std::size_t>(pixel[i]);
        colour[3 * p] = static_cast<std::uint8_t>(red[i]);
        colour[3 * p + 1] = static_cast<std::uint8_t>(green[i]);
        colour[3 * p + 2] = static_cast<std::uint8_t>(blue[i]);
        delta[p] = static_cast<float>(delta_prime[i]);
        holes[p] = 0;
      } else if (pixel[i] == kCellIsComplex) {
        paint_complex(i);
      }
    }
}

// Two warped rows: cell row j needs rows j and j + 1, and consecutive cell rows of a run
// share one, so each reference row is warped about once.
class VertexRowCache {
 public:
  VertexRowCache(const Reference& ref, const WarpPlan& plan, int W, int H,
                 std::int32_t* point_targets)
      : ref_(ref), plan_(plan), W_(W), H_(H), point_targets_(point_targets) {
    for (VertexRow& r : rows_) {
      r.y = -1;
      r.resize(ref.view().width());
    }
  }
  const VertexRow& row(int y, int keep) {
    for (VertexRow& r : rows_)
      if (r.y == y) return r;
    VertexRow& slot = rows_[0].y == keep ? rows_[1] : rows_[0];
    const int n = ref_.view().width();
    warp_vertex_row(plan_, ref_.delta().row(y), n, y, W_, H_, slot);
    slot.y = y;
    slot.rgb = ref_.colour().row(y);
    slot.delta = ref_.delta().row(y);
    std::int32_t* targets = point_targets_ + static_cast<std::size_t>(y) * n;
    store_targets(slot.point_target.data(), n, targets);
    widen_colours(slot.rgb, n, slot.red.data(), slot.green.data(), slot.blue.data());
    return slot;
  }

 private:
  const Reference& ref_;
  const WarpPlan& plan_;
  int W_, H_;
  std::int32_t* point_targets_;
  static thread_local VertexRow rows_[2];
};

thread_local VertexRow VertexRowCache::rows_[2];

// plain's point pass (paint_points_into_holes with the holes the mesh left), from the
// targets the row warps stored. Only samples whose target was a hole paint, and such a
// sample's δ' is recomputed exactly as the point warp computes it.
void paint_points_into_holes(const Reference& ref, const WarpPlan& plan,
                             const std::int32_t* targets, WarpedImage& out) {
  // The holes the mesh left are where points may paint, even over an earlier point: a
  // pixel a point paints is marked 2 (still allowed, no longer a hole) and turned to 0 at
  // the end, so no copy of the mask is needed.
  const int n = ref.view().width(), m = ref.view().height();
  const OcclusionOrder order = OcclusionOrder::for_pixels(plan.epipole, n, m);
  std::uint8_t* const hole = out.holes.data();
  for (const IndexRun& rows : order.rows) {
    for (int y = rows.begin; y != rows.end; y += rows.step) {
      const std::int32_t* target = targets + static_cast<std::size_t>(y) * n;
      const float* delta_row = ref.delta().row(y);
      const Vec3 rt = plan.A.col(1) * y + plan.A.col(2);
      for (const IndexRun& cols : order.columns) {
        for (int x = cols.begin; x != cols.end; x += cols.step) {
          const std::int32_t t = target[x];
          if (t < 0 || !hole[t]) continue;
          const float d = delta_row[x];
          const double hw = rt.z + static_cast<double>(x) * plan.A(2, 0) + d * plan.e.z;
          const float dp = static_cast<float>(d * (1.0 / hw));
          const std::uint8_t* rgb = ref.colour().row(y) + 3 * x;
          const std::uint8_t r = rgb[0], g = rgb[1], b = rgb[2];
          std::uint8_t* c = out.colour.data() + 3 * static_cast<std::size_t>(t);
          c[0] = r;
          c[1] = g;
          c[2] = b;
          out.delta.data()[t] = dp;
          hole[t] = 2;
        }
      }
    }
  }
  for (std::size_t i = 0; i < out.holes.size(); ++i) hole[i] &= 1;  // 2 (painted) -> 0
}

}  // namespace

void paint_facets(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out) {
  const int n = ref.view().width(), m = ref.view().height();
  const int W = out.colour.width(), H = out.colour.height();
  // Every sample's point target: the cell rows cover every reference row, and each row
  // stores its targets when it is warped.
  if (n < 2 || m < 2) {  // no cells at all: only the point pass paints
    plain::paint_facets(ref, plan, order, options, out);
    return;
  }
  thread_local std::vector<std::int32_t> targets;
  std::int32_t* point_targets = thread_buffer(targets, n * m);
  VertexRowCache cache(ref, plan, W, H, point_targets);
  thread_local CellRow settled;
  const CellResults results = settled.resize(n - 1);
  const CellLimits limits{double(W), double(H), options.max_facet_extent_px,
                          options.break_relative_delta};
  for (const IndexRun& rows : order.rows) {
    for (int j = rows.begin; j != rows.end; j += rows.step) {
      const VertexRow& top = cache.row(j, j + 1);
      const VertexRow& bottom = cache.row(j + 1, j);
      settle_simple_cells(top.arrays(), bottom.arrays(), n - 1, limits, results);
      // Invariant: cells are painted in the facet order, each exactly as plain paints it.
      paint_cell_row(results, order, out, [&](int i) {
        paint_complex_cell(top, bottom, i, plan, options, W, H, out);
      });
    }
  }
  paint_points_into_holes(ref, plan, point_targets, out);
}

}  // namespace stereocast::detail::fast
