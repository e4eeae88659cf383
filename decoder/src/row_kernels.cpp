// The table of row kernels for each CPU level (row_kernels.h), and the plain set's.
#include "row_kernels.h"

#include "warp_facet_cells_fast.h"

namespace stereocast::detail::fast {
namespace {

RowKernels table_for(CpuLevel level) {
  RowKernels table{};
  table.level = level;
  init_point_row_kernels(table, level);
  init_facet_row_kernels(table, level);
  init_cell_row_kernels(table, level);
  init_composite_row_kernels(table, level);
  init_fetch_row_kernels(table, level);
  init_colour_row_kernels(table, level);
  return table;
}

}  // namespace

const RowKernels& row_kernels() {
  return ::stereocast::detail::table_at_level<RowKernels, table_for>();
}

const RowKernels& plain_row_kernels() {
  static const RowKernels table = [] {
    RowKernels t = table_for(CpuLevel::kBaseline);
    t.warp_point_row = plain::warp_point_row;
    t.warp_splat_row = plain::warp_splat_row;
    t.warp_vertex_row = plain::warp_vertex_row;
    t.settle_simple_cells = plain::settle_simple_cells;
    return t;
  }();
  return table;
}

}  // namespace stereocast::detail::fast
