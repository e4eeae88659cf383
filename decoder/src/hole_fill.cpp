// fill_holes_from_background(): the residual holes no reference covered, completed from the
// background side (see composite.h for the two rules).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "stereocast/composite.h"

namespace stereocast {
namespace {

// std::lround(x) for 0 <= x < 256 (as composite.cpp's): halves round up.
inline std::uint8_t round_to_byte(float x) { return std::uint8_t(int(double(x) + 0.5)); }

// One of a hole pixel's nearest covered pixels along a row or column.
struct Candidate {
  int x, y;
  float distance, delta;
  int period;  // kPeriodicExtension's period of the background beyond it (0: none)
};

// Within 10% of the farthest δ' (the smallest): the background side of the hole.
inline bool is_background(float delta, float farthest) { return delta <= 1.1f * farthest + 1e-12f; }

// The pixel whose colour candidate `c` gives hole pixel (x, y) under the reflection rule: the
// hole mirrored about its edge next to `c`, so the hole pixel k samples in takes the sample
// k - 1 beyond `c`, continuing the background's texture across the edge as its mirror image.
// Only a covered background sample qualifies (a reflection past the background's own extent
// would fetch the occluder or another hole); otherwise `c` itself, today's rule.
const std::uint8_t* reflected_colour(const WarpedImage& image, const Candidate& c, int x, int y,
                                     float farthest) {
  const int k = int(c.distance);
  const int dx = (c.x > x) - (c.x < x), dy = (c.y > y) - (c.y < y);
  const int sx = c.x + (k - 1) * dx, sy = c.y + (k - 1) * dy;
  if (image.colour.contains(sx, sy) && !image.holes.at(sx, sy) &&
      is_background(image.delta.at(sx, sy), farthest))
    return &image.colour.at(sx, sy);
  return &image.colour.at(c.x, c.y);
}

constexpr int kMaxPeriod = 24, kPeriodSamples = 2 * kMaxPeriod;

// The period (2..kMaxPeriod samples) of the covered pixels on (cx, cy)'s surface (δ' within
// 10%) from it along (dx, dy), away from the hole; 0 where they do not repeat. Of the lags
// past the autocorrelation's first negative value (of the channel sum), the smallest within
// 90% of the best, if that best is at least 0.6: a texture's multiples of its period score
// as well as the period.
int background_period(const WarpedImage& image, int cx, int cy, int dx, int dy) {
  const float surface = image.delta.at(cx, cy);
  float a[kPeriodSamples];
  int n = 0;
  for (int x = cx, y = cy;
       n < kPeriodSamples && image.colour.contains(x, y) && !image.holes.at(x, y) &&
       std::abs(image.delta.at(x, y) - surface) <= 0.1f * surface;
       x += dx, y += dy) {
    const std::uint8_t* c = &image.colour.at(x, y);
    a[n++] = float(c[0] + c[1] + c[2]);
  }
  const int max_lag = std::min(kMaxPeriod, n / 2);
  if (max_lag < 2) return 0;
  float mean = 0;
  for (int i = 0; i < n; ++i) mean += a[i];
  mean /= float(n);
  for (int i = 0; i < n; ++i) a[i] -= mean;
  // r[lag]: normalised autocorrelation. A period shows as a rise after r has turned
  // negative (half a period away the texture is in opposite phase); a smooth gradient, whose
  // r only falls from lag 1, has none.
  float r[kMaxPeriod + 1] = {}, best = 0;
  int first_negative = 0;
  for (int lag = 1; lag <= max_lag; ++lag) {
    float ab = 0, aa = 0, bb = 0;
    for (int i = 0; i + lag < n; ++i) {
      ab += a[i] * a[i + lag];
      aa += a[i] * a[i];
      bb += a[i + lag] * a[i + lag];
    }
    // Below about one grey level per sample there is no texture to continue.
    r[lag] = aa > 9.0f * float(n - lag) && bb > 0 ? ab / std::sqrt(aa * bb) : 0;
    if (first_negative == 0 && r[lag] < 0) first_negative = lag;
    if (first_negative != 0) best = std::max(best, r[lag]);
  }
  if (first_negative == 0 || best < 0.6f) return 0;
  for (int lag = std::max(2, first_negative + 1); lag <= max_lag; ++lag)
    if (r[lag] >= 0.9f * best) return lag;
  return 0;
}

// background_period() of the pixels a column's nearest covered pixel above (or below) takes
// in turn, recomputed only when that pixel changes.
struct PeriodCache {
  std::vector<int> row, period;
  void reset(int W) {
    row.assign(W, -1);
    period.assign(W, 0);
  }
  int at(const WarpedImage& image, int x, int y, int dy) {
    if (row[x] != y) row[x] = y, period[x] = background_period(image, x, y, 0, dy);
    return period[x];
  }
};

// The pixel whose colour candidate `c` (period `period` away from the hole, 0: none) gives
// the hole pixel (x, y) under kPeriodicExtension.
const std::uint8_t* extended_colour(const WarpedImage& image, const Candidate& c, int x, int y,
                                    int period) {
  if (period == 0) return &image.colour.at(c.x, c.y);
  const int k = int(c.distance);
  const int dx = (c.x > x) - (c.x < x), dy = (c.y > y) - (c.y < y);
  const int beyond = period * ((k + period - 1) / period) - k;  // 0 <= beyond < period
  return &image.colour.at(c.x + beyond * dx, c.y + beyond * dy);
}

}  // namespace

void fill_holes_from_background(WarpedImage& image, HoleFill rule) {
  const int W = image.colour.width(), H = image.colour.height();
  // below[x]: the nearest covered row at or after the last one searched in column x (H: none
  // left). It only moves down, and is searched again only for a hole below it, so each
  // column is scanned once in all: no W x H table. Per-thread storage: no per-frame allocation.
  thread_local std::vector<int> above, below;
  above.assign(W, -1);
  below.assign(W, -1);
  const bool periodic = rule == HoleFill::kPeriodicExtension;
  // The planes as raw pointers: a byte store may alias anything, so pointers and sizes read
  // through `image` would be reloaded after every store.
  std::uint8_t* const colour = image.colour.data();
  float* const delta = image.delta.data();
  const std::uint8_t* const hole = image.holes.data();
  const auto at = [W](int x, int y) { return std::size_t(y) * std::size_t(W) + std::size_t(x); };
  thread_local PeriodCache above_period, below_period;
  if (periodic) above_period.reset(W), below_period.reset(W);
  const auto covered_below = [&](int x, int y) {  // at or below y (y a hole: below it), or -1
    int& b = below[x];
    if (b < y && b != H) {
      b = y;
      while (b < H && hole[at(x, b)]) ++b;
    }
    return b == H ? -1 : b;
  };
  for (int y = 0; y < H; ++y) {
    const std::uint8_t* holes = hole + at(0, y);
    // Covered pixels become the nearest covered pixel above for the rows below (a select,
    // which vectorises); holes are then visited run by run.
    unsigned any_hole = 0;
    for (int x = 0; x < W; ++x) {
      above[x] = holes[x] ? above[x] : y;
      any_hole |= holes[x];
    }
    if (!any_hole) continue;  // no hole in the row (the common case)
    for (int run_begin = 0; run_begin < W; ++run_begin) {
      if (!holes[run_begin]) continue;
      int run_end = run_begin;
      while (run_end < W && holes[run_end]) ++run_end;
      // The nearest covered pixels left and right of every hole of the run.
      const int left = run_begin - 1, right = run_end < W ? run_end : -1;
      const int left_period = periodic && left >= 0 ? background_period(image, left, y, -1, 0) : 0;
      const int right_period =
          periodic && right >= 0 ? background_period(image, right, y, 1, 0) : 0;
      for (int x = run_begin; x < run_end; ++x) {
        // The nearest covered pixel in each of the four directions.
        Candidate c[4];
        int n = 0;
        const auto add = [&](int cx, int cy, int period) {
          c[n++] = {cx, cy, float(std::abs(cx - x) + std::abs(cy - y)), delta[at(cx, cy)], period};
        };
        if (left >= 0) add(left, y, left_period);
        if (right >= 0) add(right, y, right_period);
        if (above[x] >= 0) add(x, above[x], periodic ? above_period.at(image, x, above[x], -1) : 0);
        if (const int b = covered_below(x, y); b >= 0)
          add(x, b, periodic ? below_period.at(image, x, b, 1) : 0);
        if (n == 0) continue;  // nothing covered in any direction
        // The background side: the candidates within 10% of the farthest (smallest δ'),
        // blended by inverse distance, so the fill is smooth but never takes the occluder's
        // colour.
        float farthest = c[0].delta;
        for (int i = 1; i < n; ++i) farthest = std::min(farthest, c[i].delta);
        float rgb[3] = {0, 0, 0}, total = 0;
        for (int i = 0; i < n; ++i) {
          if (!is_background(c[i].delta, farthest)) continue;
          const float w = 1.0f / c[i].distance;
          const std::uint8_t* src = rule == HoleFill::kBackgroundReflection
                                        ? reflected_colour(image, c[i], x, y, farthest)
                                    : periodic ? extended_colour(image, c[i], x, y, c[i].period)
                                               : colour + 3 * at(c[i].x, c[i].y);
          for (int k = 0; k < 3; ++k) rgb[k] += w * src[k];
          total += w;
        }
        for (int k = 0; k < 3; ++k) colour[3 * at(x, y) + k] = round_to_byte(rgb[k] / total);
        delta[at(x, y)] = farthest;
      }
      run_begin = run_end;
    }
  }
}

}  // namespace stereocast
