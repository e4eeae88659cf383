// The table of row kernels for each CPU level (row_kernels.h), and the plain set's.
#include "row_kernels.h"

#include <array>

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
  return table;
}

}  // namespace

const RowKernels& row_kernels() {
  static const std::array<RowKernels, 3> tables = {table_for(CpuLevel::kBaseline),
                                                   table_for(CpuLevel::kX86_64_v3),
                                                   table_for(CpuLevel::kX86_64_v4)};
  return tables[std::size_t(cpu_level())];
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
