// The vectorised half of the fast facet kernel: for a whole row of cells at once, in memory
// order, it settles every "simple" cell — the common one, whose four corners are valid, one
// surface by the cheap relative-δ test, small, and bound one pixel centre or two side by
// side — computing the pixels it paints as the scalar rasteriser (rasterise_triangle) would, in
// single precision. Everything else is left to the scalar cell painter. The caller then paints the
// results in occlusion order.
#pragma once

#include "warp_rows_fast.h"

namespace stereocast::detail::fast {

// One warped reference row as the cell stage reads it (structure of arrays, one value per
// sample; see VertexRow in warp_facets_fast.cpp).
struct VertexArrays {
  const float *u, *v, *delta, *delta_prime, *valid;
  const float *u_ceil, *u_floor, *v_ceil, *v_floor;
  const float *red, *green, *blue;
};

// What a cell paints: pixel >= 0, the desired pixel index with its colour (rounded and
// clamped, still a float) and δ'; kCellPaintsNothing; or kCellIsComplex, for the scalar
// painter.
struct CellResults {
  std::int32_t* pixel;
  float *red, *green, *blue, *delta_prime;
  // A second pixel the cell paints (a cell that bounds two centres), or kCellPaintsNothing.
  std::int32_t* second_pixel;
  float *second_red, *second_green, *second_blue, *second_delta_prime;
};
inline constexpr std::int32_t kCellPaintsNothing = -1, kCellIsComplex = -2;

// The pixel-centre bounds of an invalid vertex (VertexArrays::u_ceil and the others): they
// never widen a box.
inline constexpr float kNoLow = 1 << 29, kNoHigh = -(1 << 29);

struct CellLimits {
  int width, height;     // of the desired image
  float max_extent;      // WarpOptions::max_facet_extent_px
  float relative_delta;  // WarpOptions::break_relative_delta
};

// The cell stage, RowKernels::settle_simple_cells (row_kernels.h), settles cells
// 0 .. cells − 1 between rows `top` and `bottom`.

}  // namespace stereocast::detail::fast

namespace stereocast::detail::plain {
// The plain cell stage (warp_facets.cpp): every cell to the scalar rasteriser.
void settle_simple_cells(const fast::VertexArrays& top, const fast::VertexArrays& bottom, int cells,
                         const fast::CellLimits& limits, const fast::CellResults& out);
}  // namespace stereocast::detail::plain
