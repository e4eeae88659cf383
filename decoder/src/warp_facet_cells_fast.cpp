// See warp_facet_cells_fast.h. Every quantity here is a float (or an int32, the same width)
// and every decision a select, so that the loop vectorises sixteen cells to an AVX-512
// register; the arithmetic of an accepted cell is the rasteriser's, operation for operation,
// in single precision.
#include "warp_facet_cells_fast.h"

#include "row_kernels.h"

// The arrays come from distinct buffers; STEREOCAST_ROW_LOOP_IVDEP tells GCC so, which spares
// it run-time overlap checks for two dozen streams that it would otherwise refuse to vectorise.
// The loop body must be one straight block for the vectoriser: a call stops it.
#if defined(__GNUC__)
#define STEREOCAST_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define STEREOCAST_ALWAYS_INLINE inline
#endif

namespace stereocast::detail::fast {
namespace {

struct Vertex {
  float u, v, delta_prime, red, green, blue;
};

inline Vertex vertex(const VertexArrays& r, int x) {
  return {r.u[x], r.v[x], r.delta_prime[x], r.red[x], r.green[x], r.blue[x]};
}

// The scalar rasteriser's edge function of a→b at p, the edge in canonical order. Its tie flag
// is not needed here: a pixel centre exactly on an edge sends its cell to the scalar painter.
inline float edge_value(const Vertex& a, const Vertex& b, float pu, float pv) {
  const bool swapped = (b.v < a.v) | ((b.v == a.v) & (b.u < a.u));
  const float au = swapped ? b.u : a.u, av = swapped ? b.v : a.v;
  const float du = (swapped ? a.u : b.u) - au, dv = (swapped ? a.v : b.v) - av;
  const float e = du * (pv - av) - dv * (pu - au);
  return swapped ? -e : e;
}

// The scalar rasteriser (rasterise_triangle) at the one pixel centre q, for corners t0, t1,
// t2: whether q is painted, and with what (colour rounded and clamped, δ'). `tie` is set when
// q lies exactly on an edge or the triangle is degenerate: then the rasteriser's tie rule
// decides, and the cell goes to the scalar painter. The rasteriser reorients a folded
// triangle (area < 0) to (t0, t2, t1). Its canonical edges are then the same three edges
// reversed, whose values are exactly negated; and its weights, a
// negated edge value times 1 / (−area), are the unflipped ones. So the flip changes only the
// signs and the order of the sums.
STEREOCAST_ALWAYS_INLINE bool triangle_at(const Vertex& t0, const Vertex& t1, const Vertex& t2,
                                          float qu, float qv, Vertex& paint, bool& tie) {
  const float area = edge_value(t0, t1, t2.u, t2.v);
  const float b0 = edge_value(t1, t2, qu, qv);  // weighs t0
  const float b1 = edge_value(t2, t0, qu, qv);  // weighs t1
  const float b2 = edge_value(t0, t1, qu, qv);  // weighs t2
  // Inside: every edge value has the sign of the area (a product, not a select on the flip,
  // which GCC cannot vectorise). A product of 0 is a tie, or an underflow: both go to the
  // scalar painter.
  const float s0 = b0 * area, s1 = b1 * area, s2 = b2 * area;
  tie = (s0 == 0) | (s1 == 0) | (s2 == 0);
  const bool inside = (s0 > 0) & (s1 > 0) & (s2 > 0);
  const float inv_area = 1.0f / area;
  const float l0 = b0 * inv_area, l1 = b1 * inv_area, l2 = b2 * inv_area;
  // ((0 + w0) + w1) + w2 in the rasteriser's vertex order: t0, t1, t2, or t0, t2, t1 when flipped.
  const auto sum = [area](float w0, float w1, float w2) {
    return ((0.0f + w0) + (area < 0 ? w2 : w1)) + (area < 0 ? w1 : w2);
  };
  const auto channel = [](float total) {  // std::clamp(total + 0.5f, 0.0, 255.0)
    const float s = total + 0.5f;
    const float at_most_255 = 255.0f < s ? 255.0f : s;
    return s < 0.0f ? 0.0f : at_most_255;
  };
  paint.red = channel(sum(l0 * t0.red, l1 * t1.red, l2 * t2.red));
  paint.green = channel(sum(l0 * t0.green, l1 * t1.green, l2 * t2.green));
  paint.blue = channel(sum(l0 * t0.blue, l1 * t1.blue, l2 * t2.blue));
  paint.delta_prime = sum(l0 * t0.delta_prime, l1 * t1.delta_prime, l2 * t2.delta_prime);
  return inside;
}

// The cell's value at pixel centre (cx, cy), and whether the cell holds it: only the half on
// the centre's side of the diagonal can. `clean` is false where the centre lies on the
// diagonal or an edge (the rasteriser's tie rule then decides, in the scalar painter).
STEREOCAST_ALWAYS_INLINE bool at_centre(const Vertex& q00, const Vertex& q10, const Vertex& q01,
                                        const Vertex& q11, float q10_side, float cx, float cy,
                                        Vertex& paint, bool& clean) {
  const float centre_side = edge_value(q00, q11, cx, cy);
  const bool first_half = centre_side * q10_side > 0;
  // Either half as (q00, third, q11): the weights do not depend on the orientation.
  Vertex third;
  third.u = first_half ? q10.u : q01.u;
  third.v = first_half ? q10.v : q01.v;
  third.delta_prime = first_half ? q10.delta_prime : q01.delta_prime;
  third.red = first_half ? q10.red : q01.red;
  third.green = first_half ? q10.green : q01.green;
  third.blue = first_half ? q10.blue : q01.blue;
  bool tie;
  const bool inside = triangle_at(q00, third, q11, cx, cy, paint, tie);
  clean = (centre_side != 0) & !tie;
  return inside;
}

inline float min2(float a, float b) { return b < a ? b : a; }
inline float max2(float a, float b) { return a < b ? b : a; }

// The index of pixel centre (cx, cy) (integer-valued) if `inside` and in the image, else
// kCellPaintsNothing; clamped before the conversion, so that a centre off the image
// converts in range.
inline std::int32_t pixel_index(float cx, float cy, bool inside, float W, float H,
                                std::int32_t Wi) {
  const bool in_image = (cx >= 0) & (cx <= W - 1) & (cy >= 0) & (cy <= H - 1);
  const std::int32_t px = std::int32_t(max2(0.0f, min2(cx, W - 1)));
  const std::int32_t py = std::int32_t(max2(0.0f, min2(cy, H - 1)));
  return inside & in_image ? py * Wi + px : kCellPaintsNothing;
}

// A sufficient condition for the break rule (one_surface) to accept through its relative-δ test
// (computed there in float): the margin covers float rounding of the difference.
inline bool clearly_one_surface(float d0, float d1, float d2, float relative) {
  const float d_max = max2(max2(d0, d1), d2), d_min = min2(min2(d0, d1), d2);
  return (d_max - d_min) * (1 + 0x1p-20f) <= relative * d_max;
}

}  // namespace

// Invariant: out.pixel[i] >= 0 only for a cell that the rasteriser paints in exactly that one
// pixel, with exactly out's values; kCellPaintsNothing only for a cell the rasteriser paints
// nowhere.
STEREOCAST_ROW_BODY
void settle_simple_cells_body(const VertexArrays& top_rows, const VertexArrays& bottom_rows,
                              int cells, const CellLimits& limits, const CellResults& results) {
  // Local copies: the array pointers then live in registers, not behind a reference that a
  // store might alias.
  const VertexArrays top = top_rows, bottom = bottom_rows;
  const CellResults out = results;
  const std::int32_t Wi = limits.width, Hi = limits.height;
  const float W = float(Wi), H = float(Hi);
  // A quad whose corners bound one or two pixel centres, unclipped, spans less than 3 px
  // each way, so the extent test (max_extent, 64 by default) passes without being
  // evaluated. Below 3 px every cell goes to the scalar painter.
  if (!(limits.max_extent >= 3.0f)) {
    STEREOCAST_ROW_LOOP_IVDEP
    for (int i = 0; i < cells; ++i) {
      out.pixel[i] = kCellIsComplex;
      out.second_pixel[i] = kCellPaintsNothing;
    }
    return;
  }
  STEREOCAST_ROW_LOOP_IVDEP
  for (int i = 0; i < cells; ++i) {
    // The pixel-centre box of the four corners (invalid ones do not widen it), before and
    // after clipping to the image.
    const float u_lo =
        min2(min2(top.u_ceil[i], top.u_ceil[i + 1]), min2(bottom.u_ceil[i], bottom.u_ceil[i + 1]));
    const float u_hi = max2(max2(top.u_floor[i], top.u_floor[i + 1]),
                            max2(bottom.u_floor[i], bottom.u_floor[i + 1]));
    const float v_lo =
        min2(min2(top.v_ceil[i], top.v_ceil[i + 1]), min2(bottom.v_ceil[i], bottom.v_ceil[i + 1]));
    const float v_hi = max2(max2(top.v_floor[i], top.v_floor[i + 1]),
                            max2(bottom.v_floor[i], bottom.v_floor[i + 1]));
    const float x0 = max2(0.0f, u_lo), x1 = min2(W - 1, u_hi);
    const float y0 = max2(0.0f, v_lo), y1 = min2(H - 1, v_hi);
    const bool empty = (x0 > x1) | (y0 > y1);
    const Vertex q00 = vertex(top, i), q10 = vertex(top, i + 1);
    const Vertex q01 = vertex(bottom, i), q11 = vertex(bottom, i + 1);
    // One centre, or two side by side (a view that magnifies a little makes many of those).
    const bool one_centre = (u_lo == u_hi) & (v_lo == v_hi);
    const bool two_centres =
        ((u_hi == u_lo + 1) & (v_lo == v_hi)) | ((u_lo == u_hi) & (v_hi == v_lo + 1));
    const bool simple = (top.valid[i] > 0) & (top.valid[i + 1] > 0) & (bottom.valid[i] > 0) &
                        (bottom.valid[i + 1] > 0) & (one_centre | two_centres) & !empty &
                        clearly_one_surface(top.delta[i], top.delta[i + 1], bottom.delta[i + 1],
                                            limits.relative_delta) &
                        clearly_one_surface(top.delta[i], bottom.delta[i + 1], bottom.delta[i],
                                            limits.relative_delta);
    // The quad's halves as the rasteriser splits it, (q00, q10, q11) and (q00, q11, q01), lie on
    // either side of the diagonal q00–q11 unless the quad is folded (q10 and q01 on one
    // side); a folded quad goes to the scalar painter.
    const float q10_side = edge_value(q00, q11, q10.u, q10.v);
    const float q01_side = edge_value(q00, q11, q01.u, q01.v);
    const float split = q10_side * q01_side;  // negative when the halves lie on either side
    // Each centre (u_lo, v_lo) and (u_hi, v_hi), the same one for a single centre.
    Vertex first_paint, second_paint;
    bool first_clean, second_clean;
    const bool first_inside =
        at_centre(q00, q10, q01, q11, q10_side, u_lo, v_lo, first_paint, first_clean);
    const bool second_inside =
        at_centre(q00, q10, q01, q11, q10_side, u_hi, v_hi, second_paint, second_clean);
    const bool settled = simple & (split < 0) & first_clean & second_clean;
    const std::int32_t first_pixel = pixel_index(u_lo, v_lo, first_inside, W, H, Wi);
    const std::int32_t second_pixel = pixel_index(u_hi, v_hi, second_inside, W, H, Wi);
    out.pixel[i] = empty ? kCellPaintsNothing : (settled ? first_pixel : kCellIsComplex);
    out.second_pixel[i] = settled & !one_centre ? second_pixel : kCellPaintsNothing;
    out.red[i] = first_paint.red;
    out.green[i] = first_paint.green;
    out.blue[i] = first_paint.blue;
    out.delta_prime[i] = first_paint.delta_prime;
    out.second_red[i] = second_paint.red;
    out.second_green[i] = second_paint.green;
    out.second_blue[i] = second_paint.blue;
    out.second_delta_prime[i] = second_paint.delta_prime;
  }
}

void init_cell_row_kernels(RowKernels& table, CpuLevel level) {
  STEREOCAST_FILL_ROW_KERNEL(table, settle_simple_cells, level);
}

}  // namespace stereocast::detail::fast
