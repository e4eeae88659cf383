#include "stereocast/composite.h"

#include <algorithm>
#include <cassert>
#include <vector>

#include "composite_plain.h"
#include "row_kernels.h"

namespace stereocast {
namespace {

// std::lround(x) for 0 <= x < 256, without the libm call: x + 0.5 is exact in double for a
// float x, and truncation of a non-negative value is its floor, so halves round up as lround does.
inline std::uint8_t round_to_byte(float x) { return std::uint8_t(int(double(x) + 0.5)); }

}  // namespace

namespace detail {

void composite_plain(WarpedImage& accumulated, Plane<float>& weight, const WarpedImage& next,
                     float next_weight, double same_surface_tolerance) {
  assert(accumulated.colour.same_size(next.colour) && accumulated.colour.same_size(weight));
  const float nearer = float(1.0 + same_surface_tolerance);
  const int W = accumulated.colour.width();
  for (int y = 0; y < accumulated.colour.height(); ++y) {
    // Row pointers: a byte store may alias anything, so values read through the planes
    // would be reloaded after every store.
    const std::uint8_t* const next_holes = next.holes.row(y);
    const float* const next_delta = next.delta.row(y);
    const std::uint8_t* const next_colour = next.colour.row(y);
    std::uint8_t* const holes = accumulated.holes.row(y);
    float* const delta = accumulated.delta.row(y);
    std::uint8_t* const colour = accumulated.colour.row(y);
    float* const w_row = weight.row(y);
    for (int x = 0; x < W; ++x) {
      if (next_holes[x]) continue;
      const float d_next = next_delta[x];
      std::uint8_t* c = colour + 3 * x;
      const std::uint8_t* n = next_colour + 3 * x;
      if (!holes[x]) {
        const float d_acc = delta[x];
        if (d_acc > nearer * d_next) continue;  // what is there is nearer
        if (!(d_next > nearer * d_acc)) {       // one surface: blend
          const float f = next_weight / (w_row[x] + next_weight);
          for (int k = 0; k < 3; ++k) c[k] = round_to_byte(c[k] + f * (n[k] - c[k]));
          delta[x] = d_acc + f * (d_next - d_acc);
          w_row[x] += next_weight;
          continue;
        }
      }
      c[0] = n[0];
      c[1] = n[1];
      c[2] = n[2];
      delta[x] = d_next;
      holes[x] = 0;
      w_row[x] = next_weight;
    }
  }
}

}  // namespace detail

namespace {

// The outcome of compositing every pixel of one row (see composite() below); factor gets the
// colour factor t of each colour byte.
STEREOCAST_ROW_BODY
void composite_row_decisions_body(int W, float nearer, float next_weight,
                                  const std::uint8_t* __restrict next_holes,
                                  const float* __restrict next_delta,
                                  std::uint8_t* __restrict holes, float* __restrict delta,
                                  float* __restrict w_row, float* __restrict factor) {
  STEREOCAST_ROW_LOOP_IVDEP
  for (int x = 0; x < W; ++x) {
    const bool next_covered = next_holes[x] == 0, covered = holes[x] == 0;
    const float d_acc = delta[x], d_next = next_delta[x], w = w_row[x];
    const bool keep = (!next_covered) | (covered & (d_acc > nearer * d_next));
    const bool blend = (!keep) & covered & (!(d_next > nearer * d_acc));
    const float f = next_weight / (w + next_weight);
    const float t = keep ? 0.0f : (blend ? f : 1.0f);
    delta[x] = keep ? d_acc : (blend ? d_acc + f * (d_next - d_acc) : d_next);
    w_row[x] = keep ? w : (blend ? w + next_weight : next_weight);
    holes[x] = keep ? holes[x] : std::uint8_t(0);
    factor[3 * x] = factor[3 * x + 1] = factor[3 * x + 2] = t;
  }
}

STEREOCAST_ROW_BODY
void composite_row_colours_body(int bytes, const float* __restrict factor,
                                const std::uint8_t* __restrict next_colour,
                                std::uint8_t* __restrict colour) {
  STEREOCAST_ROW_LOOP_IVDEP
  for (int k = 0; k < bytes; ++k) {
    const int c = colour[k], n = next_colour[k];
    colour[k] = round_to_byte(float(c) + factor[k] * float(n - c));
  }
}

// Both composite()s: composite_plain's result, in two passes over each row that the
// compiler vectorises. The first decides every pixel's outcome from the planar δ', hole and
// weight rows, as a colour factor t (keep: 0, replace: 1, blend: next's share of the weight)
// and the new δ', weight and hole; the second applies t to the interleaved colour bytes.
// c + t·(n − c) is c for t = 0 and n for t = 1 exactly (small integers in float), and is the
// blend's own expression otherwise. `weight_row(y)` gives row y's weights, read and updated.
template <typename WeightRow>
void composite_rows(WarpedImage& accumulated, const WarpedImage& next, float next_weight,
                    double same_surface_tolerance, WeightRow&& weight_row) {
  assert(accumulated.colour.same_size(next.colour));
  const float nearer = float(1.0 + same_surface_tolerance);
  const int W = accumulated.colour.width();
  thread_local std::vector<float> factor;
  if (factor.size() < 3 * std::size_t(W)) factor.resize(3 * std::size_t(W));
  const detail::fast::RowKernels& kernels = detail::fast::row_kernels();
  for (int y = 0; y < accumulated.colour.height(); ++y) {
    kernels.composite_row_decisions(W, nearer, next_weight, next.holes.row(y), next.delta.row(y),
                                    accumulated.holes.row(y), accumulated.delta.row(y),
                                    weight_row(y), factor.data());
    kernels.composite_row_colours(3 * W, factor.data(), next.colour.row(y),
                                  accumulated.colour.row(y));
  }
}

}  // namespace

void detail::fast::init_composite_row_kernels(RowKernels& table, CpuLevel level) {
  STEREOCAST_FILL_ROW_KERNEL(table, composite_row_decisions, level);
  STEREOCAST_FILL_ROW_KERNEL(table, composite_row_colours, level);
}

void composite(WarpedImage& accumulated, Plane<float>& weight, const WarpedImage& next,
               float next_weight, double same_surface_tolerance) {
  assert(accumulated.colour.same_size(weight));
  composite_rows(accumulated, next, next_weight, same_surface_tolerance,
                 [&](int y) { return weight.row(y); });
}

void composite(WarpedImage& accumulated, float accumulated_weight, const WarpedImage& next,
               float next_weight, double same_surface_tolerance) {
  // One row of the uniform weights, refilled per row: the updated weights are not needed.
  thread_local std::vector<float> row;
  const std::size_t W = std::size_t(accumulated.colour.width());
  if (row.size() < W) row.resize(W);
  composite_rows(accumulated, next, next_weight, same_surface_tolerance, [&](int) {
    std::fill(row.begin(), row.begin() + std::ptrdiff_t(W), accumulated_weight);
    return row.data();
  });
}

}  // namespace stereocast
