// The plain twins of the facet kernel's rows (row_kernels.h): the mesh vertices of a
// reference row warped in double precision, and a cell stage that settles nothing, so that
// every cell is drawn by the scalar rasteriser (warp_facets_fast.cpp), which is the facet
// kernel's definition. The fast set's vertex row works in single precision and its cell
// stage settles the common cells without rasterising; test_warp_fast compares the two sets'
// warps.
#include <cmath>

#include "warp_facet_cells_fast.h"
#include "warp_kernels.h"
#include "warp_rows_fast.h"

namespace stereocast::detail::plain {

void warp_vertex_row(const WarpPlan& plan, int y, const float* delta_row, int n, int W, int H,
                     float* hx, float* hy, float* hw, float* u, float* v, float* delta_prime,
                     float* valid, float* u_ceil, float* u_floor, float* v_ceil, float* v_floor,
                     std::int32_t* point_targets) {
  const Vec3 rt = plan.A.col(1) * y + plan.A.col(2);
  const RowWarp row(plan, y);
  for (int x = 0; x < n; ++x) {
    const double d = delta_row[x];
    const double wx = rt.x + x * plan.A(0, 0) + d * plan.e.x;
    const double wy = rt.y + x * plan.A(1, 0) + d * plan.e.y;
    const double ww = rt.z + x * plan.A(2, 0) + d * plan.e.z;
    const bool ok = is_known_delta(delta_row[x]) && ww > 0;
    hx[x] = float(wx), hy[x] = float(wy), hw[x] = float(ww);
    u[x] = float(wx / ww), v[x] = float(wy / ww);
    delta_prime[x] = float(d / ww);
    valid[x] = ok ? 1.0f : 0.0f;
    // The pixel-centre bounds of the vertex as stored (its float position), clamped to
    // [−2, W + 1] and [−2, H + 1], which changes no clipped box.
    const float uc = fast::clamp_to(u[x], -2.0f, float(W) + 1),
                vc = fast::clamp_to(v[x], -2.0f, float(H) + 1);
    u_ceil[x] = ok ? std::ceil(uc) : fast::kNoLow;
    v_ceil[x] = ok ? std::ceil(vc) : fast::kNoLow;
    u_floor[x] = ok ? std::floor(uc) : fast::kNoHigh;
    v_floor[x] = ok ? std::floor(vc) : fast::kNoHigh;
    float unused_delta_prime;
    point_targets[x] = point_target(row, x, delta_row[x], W, H, unused_delta_prime);
  }
}

void settle_simple_cells(const fast::VertexArrays&, const fast::VertexArrays&, int cells,
                         const fast::CellLimits&, const fast::CellResults& out) {
  for (int i = 0; i < cells; ++i) {
    out.pixel[i] = fast::kCellIsComplex;
    out.second_pixel[i] = fast::kCellPaintsNothing;
  }
}

}  // namespace stereocast::detail::plain
