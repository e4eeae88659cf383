#include "stereocast/composite.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>


namespace stereocast {
namespace {

// std::lround(x) for 0 <= x < 256, without the libm call: x + 0.5 is exact in double for a
// float x, and truncation of a non-negative value is its floor, so halves round up as lround does.
inline std::uint8_t round_to_byte(float x) { return std::uint8_t(int(double(x) + 0.5)); }

}  // namespace

void composite(WarpedImage& accumulated, Plane<float>& weight, const WarpedImage& next,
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

void fill_holes_from_background(WarpedImage& image) {
  const int W = image.colour.width(), H = image.colour.height();
  // below[x]: the nearest covered row at or after the last one searched in column x (H: none
  // left). It only moves down, and is searched again only for a hole below it, so each
  // column is scanned once in all: no W x H table. Per-thread storage: no per-frame allocation.
  thread_local std::vector<int> above, left, right, below;
  above.assign(W, -1);
  below.assign(W, -1);
  left.resize(W);
  right.resize(W);
  const auto covered_below = [&](int x, int y) {  // at or below y (y a hole: below it), or -1
    int& b = below[x];
    if (b < y && b != H) {
      b = y;
      while (b < H && image.holes.at(x, b)) ++b;
    }
    return b == H ? -1 : b;
  };
  struct Candidate {
    int x, y;
    float distance, delta;
  };
  for (int y = 0; y < H; ++y) {
    const std::uint8_t* holes = image.holes.row(y);
    unsigned any_hole = 0;  // an OR over the row, which vectorises
    for (int x = 0; x < W; ++x) any_hole |= holes[x];
    if (!any_hole) {  // no hole in the row (the common case)
      for (int x = 0; x < W; ++x) above[x] = y;
      continue;
    }
    for (int x = 0, last = -1; x < W; ++x) left[x] = last = holes[x] ? last : x;
    for (int x = W - 1, last = -1; x >= 0; --x) right[x] = last = holes[x] ? last : x;
    for (int x = 0; x < W; ++x) {
      if (!holes[x]) {
        above[x] = y;
        continue;
      }
      // The nearest covered pixel in each of the four directions.
      Candidate c[4];
      int n = 0;
      const auto add = [&](int cx, int cy) {
        c[n++] = {cx, cy, float(std::abs(cx - x) + std::abs(cy - y)), image.delta.at(cx, cy)};
      };
      if (left[x] >= 0) add(left[x], y);
      if (right[x] >= 0) add(right[x], y);
      if (above[x] >= 0) add(x, above[x]);
      if (const int b = covered_below(x, y); b >= 0) add(x, b);
      if (n == 0) continue;  // nothing covered in any direction
      // The background side: the candidates within 10% of the farthest (smallest δ'), blended
      // by inverse distance, so the fill is smooth but never takes the occluder's colour.
      float farthest = c[0].delta;
      for (int i = 1; i < n; ++i) farthest = std::min(farthest, c[i].delta);
      float rgb[3] = {0, 0, 0}, total = 0;
      for (int i = 0; i < n; ++i) {
        if (!(c[i].delta <= 1.1f * farthest + 1e-12f)) continue;
        const float w = 1.0f / c[i].distance;
        const std::uint8_t* src = &image.colour.at(c[i].x, c[i].y);
        for (int k = 0; k < 3; ++k) rgb[k] += w * src[k];
        total += w;
      }
      for (int k = 0; k < 3; ++k) image.colour.at(x, y, k) = round_to_byte(rgb[k] / total);
      image.delta.at(x, y) = farthest;
    }
  }
}

}  // namespace stereocast
