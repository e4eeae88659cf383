// Facet reconstruction: each 2x2 neighbourhood of reference samples is two triangles,
// rasterised in the desired view in occlusion-compatible order, and left out where its
// corners are not one surface (a "rubber sheet" would join foreground to background). The
// kernel of both sets, over a table's rows (row_kernels.h; the plain rows in warp_facets.cpp):
//  - each reference row is warped once into structure-of-arrays vertex rows, which also keep
//    every vertex's pixel-centre bounds (ceil/floor of u and v) and its point-sample target
//    for the final point pass;
//  - a whole row of cells is first offered to the cell stage: the fast one
//    (warp_facet_cells_fast.cpp) settles a cell that bounds one pixel centre, is one surface
//    and has no tie, computing that pixel's value, and the ordered pass then only stores it;
//    the plain one settles none. The others (about 5% of the cells in the benchmark scene,
//    all of them in a magnified view) are drawn here by the scalar rasteriser, the
//    definition, with a cell that bounds no pixel centre skipped before any triangle test and
//    each drawn triangle's edges put in canonical order once, not per pixel;
//  - samples that no drawn triangle reached (on the image border, beside broken facets) are
//    point samples into what the mesh left empty, from the stored targets.
#include <algorithm>
#include <cmath>

#include "row_kernels.h"
#include "warp_facet_cells_fast.h"

namespace stereocast::detail::fast {
namespace {

struct VertexRow;

// A warped sample gathered for the scalar cell painter.
struct Corner {
  double u, v;                                    // desired pixel coordinates
  float delta, delta_prime;                       // reference δ and δ / w'
  std::int32_t u_ceil, u_floor, v_ceil, v_floor;  // see VertexRow
  const std::uint8_t* rgb;
  const VertexRow* row;  // where x̄' is kept, for the rare one_surface test that needs it
  int x;
};

// One warped reference row, structure of arrays (written by the vectorised loops), then
// gathered into Corners for the cells.
struct VertexRow {
  int y = -1;
  const std::uint8_t* rgb = nullptr;
  std::vector<float> hx, hy, hw, u, v;
  const float* delta = nullptr;  // the reference's δ row
  std::vector<float> delta_prime;
  // ceil/floor of the clamped u and v (integer-valued); kNoLow/kNoHigh when invalid, so
  // that an invalid corner never widens a bounding box.
  std::vector<float> u_ceil, u_floor, v_ceil, v_floor;
  std::vector<float> valid;  // 1 when δ is known and w' > 0, else 0
  std::vector<float> red, green, blue;
  VertexArrays arrays() const {
    return {u.data(),       v.data(),      delta,          delta_prime.data(),
            valid.data(),   u_ceil.data(), u_floor.data(), v_ceil.data(),
            v_floor.data(), red.data(),    green.data(),   blue.data()};
  }
  void resize(int n) {
    for (auto* b : {&hx, &hy, &hw, &u, &v, &delta_prime, &u_ceil, &u_floor, &v_ceil, &v_floor,
                    &valid, &red, &green, &blue})
      thread_buffer(*b, n);
  }
};

// The vertex of sample (x, y) in single precision (through RowWarp), with
// each vertex's pixel-centre bounds — ceil/floor of u and v clamped to [−2, W + 1], which
// changes no clipped box, or kNoLow/kNoHigh for an invalid vertex — and its point-sample
// target (point_target, whose arithmetic repeats the above and is merged with it) for the
// final point pass. Outputs are parameters, not members, so that `__restrict` tells the
// vectoriser they do not overlap.
STEREOCAST_ROW_BODY
void warp_vertex_row_body(const WarpPlan& plan, int y, const float* __restrict delta_row, int n,
                          int W, int H, float* __restrict hx_out, float* __restrict hy_out,
                          float* __restrict hw_out, float* __restrict u_out,
                          float* __restrict v_out, float* __restrict delta_prime_out,
                          float* __restrict valid_out, float* __restrict u_ceil,
                          float* __restrict u_floor, float* __restrict v_ceil,
                          float* __restrict v_floor, std::int32_t* __restrict point_targets) {
  const RowWarp k(plan, y);
  const float u_max = float(W) + 1.0f, v_max = float(H) + 1.0f;
  STEREOCAST_ROW_LOOP_IVDEP
  for (int x = 0; x < n; ++x) {
    const float d = delta_row[x];
    float hx, hy, hw;
    k.warp(x, d, hx, hy, hw);
    const float inv_w = 1.0f / hw;
    const float u = hx * inv_w, v = hy * inv_w;
    hx_out[x] = hx;
    hy_out[x] = hy;
    hw_out[x] = hw;
    u_out[x] = u;
    v_out[x] = v;
    delta_prime_out[x] = d * inv_w;
    const bool ok = known_delta(d) & (hw > 0);
    valid_out[x] = ok ? 1.0f : 0.0f;
    const float uc = clamp_to(u, -2.0f, u_max), vc = clamp_to(v, -2.0f, v_max);
    const float uf = std::floor(uc), vf = std::floor(vc);
    u_floor[x] = ok ? uf : kNoHigh;
    v_floor[x] = ok ? vf : kNoHigh;
    u_ceil[x] = ok ? (uc > uf ? uf + 1.0f : uf) : kNoLow;
    v_ceil[x] = ok ? (vc > vf ? vf + 1.0f : vf) : kNoLow;
    float unused_delta_prime;  // the same as d * inv_w, computed above
    point_targets[x] = point_target(k, x, d, W, H, unused_delta_prime);
  }
}

// The row's colours as floats, for the cell stage.
STEREOCAST_ROW_BODY
void widen_colours_body(const std::uint8_t* __restrict rgb, int n, float* __restrict red,
                        float* __restrict green, float* __restrict blue) {
  STEREOCAST_ROW_LOOP_IVDEP
  for (int x = 0; x < n; ++x) {
    red[x] = rgb[3 * x];
    green[x] = rgb[3 * x + 1];
    blue[x] = rgb[3 * x + 2];
  }
}

// The break rule (warp_kernels.h) on gathered corners, their x̄' read back from their rows.
bool one_surface(const Corner* const t[3], const WarpPlan& plan, const WarpOptions& options) {
  const auto corner = [](const Corner& m) {
    return SurfaceCorner{m.delta, m.row->hx[m.x], m.row->hy[m.x], m.row->hw[m.x], m.u, m.v};
  };
  const SurfaceCorner corners[3] = {corner(*t[0]), corner(*t[1]), corner(*t[2])};
  return detail::one_surface(corners, plan, options);
}

bool small_enough(const Corner* const t[3], double max_extent) {
  const auto [u_lo, u_hi] = std::minmax({t[0]->u, t[1]->u, t[2]->u});
  const auto [v_lo, v_hi] = std::minmax({t[0]->v, t[1]->v, t[2]->v});
  return u_hi - u_lo <= max_extent && v_hi - v_lo <= max_extent;
}

// The edge function of a→b with the endpoints put in canonical order once, so that the two
// triangles sharing an edge compute bit-identical values of opposite sign and a pixel on it
// belongs to exactly one of them (no cracks, no double painting); `owns_ties` is its tie
// flag.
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

// The scalar rasteriser: every pixel centre inside the triangle (ties to the edge that owns
// them) gets the corners' colour and δ' interpolated at its barycentric weights.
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
  const int x0 = std::max(0, lowest(&Corner::u_ceil)),
            x1 = std::min(W - 1, highest(&Corner::u_floor));
  const int y0 = std::max(0, lowest(&Corner::v_ceil)),
            y1 = std::min(H - 1, highest(&Corner::v_floor));
  const double inv_area = 1.0 / area;
  // Edge k is opposite vertex k, its value weighs that vertex.
  const CanonicalEdge edge[3] = {{*vtx[1], *vtx[2]}, {*vtx[2], *vtx[0]}, {*vtx[0], *vtx[1]}};
  const PixelPlanes planes(out);
  for (int py = y0; py <= y1; ++py) {
    for (int px = x0; px <= x1; ++px) {
      double bary[3];
      bool inside = true;
      for (int i = 0; i < 3; ++i) {
        bary[i] = edge[i].value(px, py);
        inside &= (bary[i] > 0) | ((bary[i] == 0) & edge[i].owns_ties);
      }
      if (!inside) continue;
      paint_interpolated(planes, px, py, vtx, bary, inv_area);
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

// A cell the cell stage left to the scalar painter: gathered, then rasterised.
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
  std::vector<std::int32_t> pixel, second_pixel;
  std::vector<float> red, green, blue, delta_prime;
  std::vector<float> second_red, second_green, second_blue, second_delta_prime;
  CellResults resize(int cells) {
    return {thread_buffer(pixel, cells),       thread_buffer(red, cells),
            thread_buffer(green, cells),       thread_buffer(blue, cells),
            thread_buffer(delta_prime, cells), thread_buffer(second_pixel, cells),
            thread_buffer(second_red, cells),  thread_buffer(second_green, cells),
            thread_buffer(second_blue, cells), thread_buffer(second_delta_prime, cells)};
  }
};

// Paints the settled cells of one cell row in occlusion order. Everything is held in local
// pointers: a byte store may alias anything, so pointers read through structures would be
// reloaded after every pixel.
template <typename PaintComplex>
void paint_cell_row(const CellResults& results, const OcclusionOrder& order, WarpedImage& out,
                    PaintComplex&& paint_complex) {
  const CellResults r = results;
  std::uint8_t* const colour = out.colour.data();
  float* const delta = out.delta.data();
  std::uint8_t* const holes = out.holes.data();
  const auto store = [&](std::int32_t pixel, float red, float green, float blue, float dp) {
    const std::size_t p = static_cast<std::size_t>(pixel);
    colour[3 * p] = static_cast<std::uint8_t>(red);
    colour[3 * p + 1] = static_cast<std::uint8_t>(green);
    colour[3 * p + 2] = static_cast<std::uint8_t>(blue);
    delta[p] = dp;
    holes[p] = 0;
  };
  order.for_each_column([&](int i) {
    if (r.pixel[i] >= 0)
      store(r.pixel[i], r.red[i], r.green[i], r.blue[i], r.delta_prime[i]);
    else if (r.pixel[i] == kCellIsComplex)
      paint_complex(i);
    if (r.second_pixel[i] >= 0)
      store(r.second_pixel[i], r.second_red[i], r.second_green[i], r.second_blue[i],
            r.second_delta_prime[i]);
  });
}

// Two warped rows: cell row j needs rows j and j + 1, and consecutive cell rows of a run
// share one, so each reference row is warped about once.
class VertexRowCache {
 public:
  VertexRowCache(const RowKernels& kernels, const Reference& ref, const WarpPlan& plan, int W,
                 int H, std::int32_t* point_targets)
      : ref_(ref), plan_(plan), kernels_(kernels), W_(W), H_(H), point_targets_(point_targets) {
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
    VertexRow& r = slot;
    kernels_.warp_vertex_row(plan_, y, ref_.delta().row(y), n, W_, H_, r.hx.data(), r.hy.data(),
                             r.hw.data(), r.u.data(), r.v.data(), r.delta_prime.data(),
                             r.valid.data(), r.u_ceil.data(), r.u_floor.data(), r.v_ceil.data(),
                             r.v_floor.data(), point_targets_ + static_cast<std::size_t>(y) * n);
    slot.y = y;
    slot.rgb = ref_.colour().row(y);
    slot.delta = ref_.delta().row(y);
    kernels_.widen_colours(slot.rgb, n, slot.red.data(), slot.green.data(), slot.blue.data());
    return slot;
  }

 private:
  const Reference& ref_;
  const WarpPlan& plan_;
  const RowKernels& kernels_;
  int W_, H_;
  std::int32_t* point_targets_;
  static thread_local VertexRow rows_[2];
};

thread_local VertexRow VertexRowCache::rows_[2];

// The point pass: point samples into the holes the mesh left, from the targets the row warps
// stored. Only samples whose target was a hole paint, and such a sample's δ' is recomputed
// exactly as the point warp computes it. (paint_points_into_holes is another thing: the point
// kernel as the hole filler of a second reference.)
void paint_point_pass(const Reference& ref, const WarpPlan& plan, const std::int32_t* targets,
                      WarpedImage& out) {
  // The holes the mesh left are where points may paint, even over an earlier point: a
  // pixel a point paints is marked 2 (still allowed, no longer a hole) and turned to 0 at
  // the end, so no copy of the mask is needed.
  const int n = ref.view().width(), m = ref.view().height();
  const OcclusionOrder order = OcclusionOrder::for_pixels(plan.epipole, n, m);
  std::uint8_t* const hole = out.holes.data();
  order.for_each_row([&](int y) {
    const std::int32_t* target = targets + static_cast<std::size_t>(y) * n;
    const float* delta_row = ref.delta().row(y);
    const Vec3 rt = plan.A.col(1) * y + plan.A.col(2);
    order.for_each_column([&](int x) {
      const std::int32_t t = target[x];
      if (t < 0 || !hole[t]) return;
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
    });
  });
  finish_hole_painting(out);
}

// The facet kernel on a table's rows: the fast set's (row_kernels()) or the plain set's
// (plain_row_kernels(), whose cell stage leaves every cell to the scalar rasteriser).
void paint_facets_with(const RowKernels& kernels, const Reference& ref, const WarpPlan& plan,
                       const OcclusionOrder& order, const WarpOptions& options, WarpedImage& out) {
  const int n = ref.view().width(), m = ref.view().height();
  const int W = out.colour.width(), H = out.colour.height();
  // Every sample's point target, for the point pass: the vertex rows store them as they are
  // warped, and the cell rows cover every reference row.
  thread_local std::vector<std::int32_t> targets;
  std::int32_t* point_targets = thread_buffer(targets, n * m);
  if (n < 2 || m < 2) {  // no cells at all: only the point pass paints
    thread_local std::vector<float> delta_prime;
    float* const dp = thread_buffer(delta_prime, n);
    for (int y = 0; y < m; ++y)
      kernels.warp_point_row(plan, y, ref.delta().row(y), n, W, H,
                             point_targets + static_cast<std::size_t>(y) * n, dp);
    paint_point_pass(ref, plan, point_targets, out);
    return;
  }
  VertexRowCache cache(kernels, ref, plan, W, H, point_targets);
  thread_local CellRow settled;
  const CellResults results = settled.resize(n - 1);
  const CellLimits limits{W, H, float(std::min(options.max_facet_extent_px, 1e30)),
                          float(options.break_relative_delta)};
  order.for_each_row([&](int j) {
    const VertexRow& top = cache.row(j, j + 1);
    const VertexRow& bottom = cache.row(j + 1, j);
    kernels.settle_simple_cells(top.arrays(), bottom.arrays(), n - 1, limits, results);
    // Invariant: cells are painted in the facet order, each exactly as the scalar rasteriser
    // paints it.
    paint_cell_row(results, order, out,
                   [&](int i) { paint_complex_cell(top, bottom, i, plan, options, W, H, out); });
  });
  paint_point_pass(ref, plan, point_targets, out);
}

}  // namespace

void paint_facets(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out) {
  paint_facets_with(row_kernels(), ref, plan, order, options, out);
}

void init_facet_row_kernels(RowKernels& table, CpuLevel level) {
  STEREOCAST_FILL_ROW_KERNEL(table, warp_vertex_row, level);
  STEREOCAST_FILL_ROW_KERNEL(table, widen_colours, level);
}

}  // namespace stereocast::detail::fast

namespace stereocast::detail::plain {

void paint_facets(const Reference& ref, const WarpPlan& plan, const OcclusionOrder& order,
                  const WarpOptions& options, WarpedImage& out) {
  fast::paint_facets_with(fast::plain_row_kernels(), ref, plan, order, options, out);
}

}  // namespace stereocast::detail::plain
