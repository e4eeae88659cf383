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

// One of a hole pixel's nearest covered pixels along a row or column, and the pixel whose
// colour it contributes: itself, or (kBackgroundReflection) its mirror image.
struct Candidate {
  int x, y;
  float distance, delta;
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

}  // namespace

void fill_holes_from_background(WarpedImage& image, HoleFill rule) {
  const int W = image.colour.width(), H = image.colour.height();
  // below[x]: the nearest covered row at or after the last one searched in column x (H: none
  // left). It only moves down, and is searched again only for a hole below it, so each
  // column is scanned once in all: no W x H table. Per-thread storage: no per-frame allocation.
  thread_local std::vector<int> above, below;
  above.assign(W, -1);
  below.assign(W, -1);
  const auto covered_below = [&](int x, int y) {  // at or below y (y a hole: below it), or -1
    int& b = below[x];
    if (b < y && b != H) {
      b = y;
      while (b < H && image.holes.at(x, b)) ++b;
    }
    return b == H ? -1 : b;
  };
  for (int y = 0; y < H; ++y) {
    const std::uint8_t* holes = image.holes.row(y);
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
      for (int x = run_begin; x < run_end; ++x) {
        // The nearest covered pixel in each of the four directions.
        Candidate c[4];
        int n = 0;
        const auto add = [&](int cx, int cy) {
          c[n++] = {cx, cy, float(std::abs(cx - x) + std::abs(cy - y)), image.delta.at(cx, cy)};
        };
        if (left >= 0) add(left, y);
        if (right >= 0) add(right, y);
        if (above[x] >= 0) add(x, above[x]);
        if (const int b = covered_below(x, y); b >= 0) add(x, b);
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
                                        : &image.colour.at(c[i].x, c[i].y);
          for (int k = 0; k < 3; ++k) rgb[k] += w * src[k];
          total += w;
        }
        for (int k = 0; k < 3; ++k) image.colour.at(x, y, k) = round_to_byte(rgb[k] / total);
        image.delta.at(x, y) = farthest;
      }
      run_begin = run_end;
    }
  }
}

}  // namespace stereocast
