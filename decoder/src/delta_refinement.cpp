#include "delta_refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "back_projection.h"
#include "resample.h"

namespace stereocast::detail {
namespace {

constexpr float kNoCost = std::numeric_limits<float>::infinity();

// The δ' change per step of the pair's relative parallax at each pixel (0: not refined).
// Only pixels that both references see at their transmitted δ' are refined: elsewhere the
// colours of the two would compare a surface with its occluder.
void step_sizes(const BackProjection& a, const BackProjection& b, const DeltaMap& delta,
                const DeltaRefinementOptions& options, Plane<float>& step) {
  const int W = delta.width(), H = delta.height();
  step.fill(0.0f);
  const double tolerance_px = options.range_px + 1;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const float d = delta.at(x, y);
      double ua, va, ub, vb;
      if (!is_known_delta(d) || !a.locate(x, y, d, ua, va) || !b.locate(x, y, d, ub, vb)) continue;
      if (!a.sees(x, y, ua, va, tolerance_px) || !b.sees(x, y, ub, vb, tolerance_px)) continue;
      const double rate = a.parallax_rate(x, y, d) + b.parallax_rate(x, y, d);
      if (rate > 0) step.at(x, y) = float(options.step_px / rate);
    }
  }
}

// Mean squared colour difference (per channel) of the two references at each pixel's
// back-projections with δ' moved by `k` steps; kNoCost where not refined or out of view.
void pixel_costs(const BackProjection& a, const BackProjection& b, const DeltaMap& delta,
                 const Plane<float>& step, int k, Plane<float>& cost) {
  for (int y = 0; y < delta.height(); ++y) {
    for (int x = 0; x < delta.width(); ++x) {
      cost.at(x, y) = kNoCost;
      if (!(step.at(x, y) > 0)) continue;
      const double d = double(delta.at(x, y)) + k * double(step.at(x, y));
      double ua, va, ub, vb;
      if (d < 0 || !a.locate(x, y, d, ua, va) || !b.locate(x, y, d, ub, vb)) continue;
      const std::array<float, 3> ca = sample_bilinear(a.reference().colour(), ua, va);
      const std::array<float, 3> cb = sample_bilinear(b.reference().colour(), ub, vb);
      float sum = 0;
      for (int c = 0; c < 3; ++c) sum += (ca[c] - cb[c]) * (ca[c] - cb[c]);
      cost.at(x, y) = sum / 3;
    }
  }
}

// The mean of the finite costs in the (2r + 1)² window around each pixel; kNoCost where
// fewer than half of the window's pixels have one. `column_sum` and `column_count` hold the
// vertical partial sums (storage reused from call to call).
void window_means(const Plane<float>& cost, int r, Plane<float>& column_sum,
                  Plane<float>& column_count, Plane<float>& out) {
  const int W = cost.width(), H = cost.height();
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      float sum = 0, count = 0;
      for (int k = std::max(0, y - r); k <= std::min(H - 1, y + r); ++k)
        if (std::isfinite(cost.at(x, k))) sum += cost.at(x, k), count += 1;
      column_sum.at(x, y) = sum;
      column_count.at(x, y) = count;
    }
  const float needed = 0.5f * float((2 * r + 1) * (2 * r + 1));
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      float sum = 0, count = 0;
      for (int k = std::max(0, x - r); k <= std::min(W - 1, x + r); ++k)
        sum += column_sum.at(k, y), count += column_count.at(k, y);
      out.at(x, y) = count >= needed ? sum / count : kNoCost;
    }
  }
}

// The sub-step position of the minimum of a parabola through three costs, in [−0.5, 0.5].
double parabola_minimum(double before, double at, double after) {
  const double curvature = before - 2 * at + after;
  if (!(curvature > 0) || !std::isfinite(curvature)) return 0;
  return std::clamp(0.5 * (before - after) / curvature, -0.5, 0.5);
}

}  // namespace

void refine_delta_by_photo_consistency(const Reference& a, const Reference& b, const View& desired,
                                       const DeltaRefinementOptions& options, DeltaMap& delta,
                                       SynthesisScratch& scratch) {
  const int steps = options.step_px > 0 ? int(std::floor(options.range_px / options.step_px)) : 0;
  if (steps <= 0) return;
  const int W = delta.width(), H = delta.height();
  Plane<float>& step = scratch.refinement_step;
  Plane<float>& cost = scratch.refinement_cost;
  Plane<float>& column_sum = scratch.refinement_column_sum;
  Plane<float>& column_count = scratch.refinement_column_count;
  std::vector<Plane<float>>& mean_cost = scratch.refinement_window_costs;  // k at index k + steps
  for (Plane<float>* p : {&step, &cost, &column_sum, &column_count})
    if (!p->same_size(delta)) *p = Plane<float>(W, H);
  mean_cost.resize(std::size_t(2 * steps + 1));
  for (Plane<float>& m : mean_cost)
    if (!m.same_size(delta)) m = Plane<float>(W, H);
  const BackProjection pa(a, desired), pb(b, desired);
  step_sizes(pa, pb, delta, options, step);
  for (int k = -steps; k <= steps; ++k) {
    pixel_costs(pa, pb, delta, step, k, cost);
    window_means(cost, options.window, column_sum, column_count, mean_cost[std::size_t(k + steps)]);
  }
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (!(step.at(x, y) > 0)) continue;
      const auto total = [&](int k) {
        return double(mean_cost[std::size_t(k + steps)].at(x, y)) +
               options.penalty_per_step * std::abs(k);
      };
      int best = 0;
      for (int k = -steps; k <= steps; ++k)
        if (total(k) < total(best)) best = k;
      if (!std::isfinite(total(best))) continue;
      double offset = 0;
      if (best > -steps && best < steps)
        offset = parabola_minimum(total(best - 1), total(best), total(best + 1));
      delta.at(x, y) = std::max(0.0f, float(delta.at(x, y) + (best + offset) * step.at(x, y)));
    }
  }
}

}  // namespace stereocast::detail
