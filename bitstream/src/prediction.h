// The spatial predictors of lossless planes (spec §6.2). Samples are unsigned integers and
// residuals are taken modulo 2^bits, so prediction is exactly invertible for any input.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "stereocast/bitstream.h"

namespace stereocast::bitstream_internal {

// Zig-zag keeps small negative 16-bit residuals small (0, −1, 1, −2, … → 0, 1, 2, 3, …), so
// the high byte of a residual is mostly zero (spec §7.1).
inline std::uint16_t zigzag(std::uint16_t r) {
  const auto s = static_cast<std::int16_t>(r);
  return static_cast<std::uint16_t>((static_cast<unsigned>(s) << 1) ^ (s < 0 ? 0xFFFFu : 0u));
}
inline std::uint16_t unzigzag(std::uint16_t z) {
  return static_cast<std::uint16_t>((z >> 1) ^ (0u - (z & 1u)));
}

// LOCO-I / JPEG-LS median edge detector: a = left, b = above, c = above-left.
// Definition: min(a, b) if c >= max(a, b); max(a, b) if c <= min(a, b); else a + b − c.
// Written as the equivalent clamp of a + b − c (exact integer arithmetic) to [min, max],
// which compiles without branches.
template <typename T>
inline T med(T a, T b, T c) {
  const int lo = std::min<int>(a, b), hi = std::max<int>(a, b);
  return static_cast<T>(std::clamp(int(a) + int(b) - int(c), lo, hi));
}

// The prediction of sample (x, y) from already decoded samples of one w-wide plane.
// Edges (spec §6.2): (0, 0) predicts 0; the rest of row 0 predicts its left neighbour; column
// 0 predicts the sample above it.
template <typename T>
inline T predict(Predictor p, const T* s, std::size_t w, std::size_t x, std::size_t y) {
  if (p == Predictor::kNone) return 0;
  const std::size_t i = y * w + x;
  if (y == 0) return x == 0 ? T{0} : s[i - 1];
  if (x == 0) return s[i - w];
  if (p == Predictor::kLeft) return s[i - 1];
  return med<T>(s[i - 1], s[i - w], s[i - w - 1]);
}

// Reconstruction of N planes of w x h samples, `stride` elements apart: on entry `s` holds
// residuals, on exit samples (in place, raster order, so each prediction reads only samples
// already reconstructed). The N planes are independent; stepping through them together
// gives the CPU N dependency chains to overlap. Interior samples take a loop without edge
// tests; the result is exactly predict() + residual for every sample.
template <typename T, int N>
void reconstruct_planes(T* s, std::size_t stride, std::size_t w, std::size_t h, Predictor p) {
  if (p == Predictor::kNone || w == 0) return;
  for (std::size_t x = 1; x < w; ++x)
    for (int k = 0; k < N; ++k) {
      T* q = s + k * stride;
      q[x] = static_cast<T>(q[x] + q[x - 1]);
    }
  for (std::size_t y = 1; y < h; ++y) {
    T* row[N];
    const T* above[N];
    // a = the sample just reconstructed (left), c = above-left: kept in registers, so the
    // dependency chain from one sample to the next is add + predict, not a store and reload.
    T a[N], c[N];
    for (int k = 0; k < N; ++k) {
      row[k] = s + k * stride + y * w;
      above[k] = row[k] - w;
      a[k] = row[k][0] = static_cast<T>(row[k][0] + above[k][0]);
      c[k] = above[k][0];
    }
    if (p == Predictor::kLeft) {
      for (std::size_t x = 1; x < w; ++x)
        for (int k = 0; k < N; ++k) a[k] = row[k][x] = static_cast<T>(row[k][x] + a[k]);
    } else {
      for (std::size_t x = 1; x < w; ++x)
        for (int k = 0; k < N; ++k) {
          const T b = above[k][x];
          a[k] = row[k][x] = static_cast<T>(row[k][x] + med<T>(a[k], b, c[k]));
          c[k] = b;
        }
    }
  }
}

template <typename T>
void reconstruct_plane(T* s, std::size_t w, std::size_t h, Predictor p) {
  reconstruct_planes<T, 1>(s, 0, w, h, p);
}

// Residuals of a plane: residual[i] = s[i] − prediction. Where skip[i] is set (an unknown δ
// sample) the residual is 0 and s[i] is replaced by its prediction, so that the decoder,
// which reconstructs every sample the same way, sees the same neighbours.
template <typename T>
void residual_plane(T* s, const std::uint8_t* skip, std::size_t w, std::size_t h, Predictor p,
                    T* residual) {
  for (std::size_t y = 0; y < h; ++y)
    for (std::size_t x = 0; x < w; ++x) {
      const std::size_t i = y * w + x;
      const T pred = predict<T>(p, s, w, x, y);
      if (skip && skip[i]) s[i] = pred;
      residual[i] = static_cast<T>(s[i] - pred);
    }
}

}  // namespace stereocast::bitstream_internal
