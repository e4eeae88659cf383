// The receiver's row kernels in one table, filled for a CPU level as dav1d fills its DSP
// function tables: every entry first gets the baseline build of its loop (x86-64, SSE2, what
// any CPU of the architecture runs), then each level the CPU has overrides the entries it
// builds better (x86-64-v3: AVX2 and FMA, and the hand-written AVX2 gathers; x86-64-v4:
// AVX-512). The table for the level in use is chosen at run time from the CPU's features
// (cpu_level(), stereocast/cpu_level.h); the kernels look their row loops up in it once per
// warp and never test the CPU themselves. plain_row_kernels() is the same table with the plain
// twins of the rows that have one. tests/unit/test_row_kernels.cpp checks every level's
// entries against the baseline's bit for bit, and test_warp_fast.cpp every level's warps
// against the plain set's, as dav1d's checkasm does.
//
// Each loop is written once, as a NAME_body function (always inlined) in the file of the
// kernel that uses it; detail::LevelCopies compiles it again per level, and that file's
// init_*_row_kernels() puts the copies in the table (row_kernels.cpp builds the tables).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "warp_kernels.h"
#include "warp_rows_fast.h"

namespace stereocast::detail {

// One table per channel of an RGB image, indexed by the byte.
using ChannelTables = std::array<std::array<std::uint8_t, 256>, 3>;

// Every pixel of `image` (RGB) through `tables`, by the table for cpu_level()
// (colour_tables.cpp).
void map_colours(const ChannelTables& tables, Image& image);

}  // namespace stereocast::detail

namespace stereocast::detail::fast {

struct VertexArrays;
struct CellLimits;
struct CellResults;

// The warp back from a source pixel (u, v) with its own δ to the desired view, in floats.
struct BackWarp {
  float a00, a01, a02, a10, a11, a12, a20, a21, a22, ex, ey, ez;
  explicit BackWarp(const WarpPlan& p)
      : a00(float(p.A(0, 0))),
        a01(float(p.A(0, 1))),
        a02(float(p.A(0, 2))),
        a10(float(p.A(1, 0))),
        a11(float(p.A(1, 1))),
        a12(float(p.A(1, 2))),
        a20(float(p.A(2, 0))),
        a21(float(p.A(2, 1))),
        a22(float(p.A(2, 2))),
        ex(float(p.e.x)),
        ey(float(p.e.y)),
        ez(float(p.e.z)) {}
};

// The row's sums of weighted colour and weight per pixel.
struct RowSums {
  float* r;
  float* g;
  float* b;
  float* total;
  void add(int x, float weight, const float (&rgb)[3]) const {
    r[x] += weight * rgb[0];
    g[x] += weight * rgb[1];
    b[x] += weight * rgb[2];
    total[x] += weight;
  }
};

struct RowKernels {
  CpuLevel level;
  // Points and splats (warp_points_fast.cpp): each sample of reference row y, its target pixel
  // (or −1), or box (first pixel, or −1, columns and rows), and δ'. Their plain twins are in
  // warp_points.cpp.
  void (*warp_point_row)(const WarpPlan& plan, int y, const float* delta_row, int n, int W, int H,
                         std::int32_t* pixel, float* delta_prime);
  void (*warp_splat_row)(const WarpPlan& plan, int y, float max_half, const float* delta_row, int n,
                         int W, int H, std::int32_t* first, std::int32_t* columns,
                         std::int32_t* rows, float* delta_prime);
  // Facets (warp_facets_fast.cpp, warp_facet_cells_fast.cpp): a row of mesh vertices, its
  // colours as floats, and the cells between two rows that are settled without rasterising.
  void (*warp_vertex_row)(const WarpPlan& plan, int y, const float* delta_row, int n, int W, int H,
                          float* hx, float* hy, float* hw, float* u, float* v, float* delta_prime,
                          float* valid, float* u_ceil, float* u_floor, float* v_ceil,
                          float* v_floor, std::int32_t* point_targets);
  void (*widen_colours)(const std::uint8_t* rgb, int n, float* red, float* green, float* blue);
  void (*settle_simple_cells)(const VertexArrays& top, const VertexArrays& bottom, int cells,
                              const CellLimits& limits, const CellResults& out);
  // Compositing (composite.cpp): each pixel's outcome, then the colour bytes.
  void (*composite_row_decisions)(int W, float nearer, float next_weight,
                                  const std::uint8_t* next_holes, const float* next_delta,
                                  std::uint8_t* holes, float* delta, float* w_row, float* factor);
  void (*composite_row_colours)(int bytes, const float* factor, const std::uint8_t* next_colour,
                                std::uint8_t* colour);
  // The backward colour fetch (fetch_backward_fast.cpp): locate each pixel's surface in a
  // source, read the source's δ there, test visibility, add the texture's colour.
  void (*locate_row)(const RowWarp& to_source, const float* delta_prime, const std::uint8_t* holes,
                     int n, int W, int H, float* u, float* v, std::int32_t* at);
  void (*gather_own_delta)(const float* source_delta, const std::int32_t* at, int n, float* own);
  void (*sees_row)(const BackWarp& from_source, const float* u, const float* v,
                   const std::int32_t* at, const float* own, int n, int y, float tolerance_squared,
                   std::int32_t* seen);
  void (*accumulate)(const Image& texture, bool bicubic, std::int32_t* seen, const float* u,
                     const float* v, float weight, int n, const RowSums& sums);
  // Then the row's colours: the weighted mean where the sums' weight is positive.
  void (*resolve_row)(const float* r, const float* g, const float* b, const float* total, int n,
                      std::uint8_t* colour);
  // Exposure (colour_tables.cpp): `pixels` RGB pixels through one table per channel, in
  // place. x86-64-v4 has its own copy only where the CPU also has AVX-512 VBMI.
  void (*map_colours)(const ChannelTables& tables, std::uint8_t* rgb, std::size_t pixels);
};

// The table for cpu_level(): look it up once per warp, not per row.
const RowKernels& row_kernels();
// The plain set's table: the baseline one with the plain twins of the rows that have one
// (points; splats and facet vertices in double precision; a facet cell stage that leaves every
// cell to the scalar rasteriser), which the fast rows are tested against through the warps
// they make (test_warp_fast).
const RowKernels& plain_row_kernels();

// Each kernel file's part of the table for `level`.
void init_point_row_kernels(RowKernels& table, CpuLevel level);
void init_facet_row_kernels(RowKernels& table, CpuLevel level);
void init_cell_row_kernels(RowKernels& table, CpuLevel level);
void init_composite_row_kernels(RowKernels& table, CpuLevel level);
void init_fetch_row_kernels(RowKernels& table, CpuLevel level);
void init_colour_row_kernels(RowKernels& table, CpuLevel level);

}  // namespace stereocast::detail::fast
