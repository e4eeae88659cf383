// The fast twin of the backward colour fetch (fetch_backward.h), in single precision.
//
// Each desired row is done in passes per source. Two row kernels compiled per CPU level
// (warp_rows_fast.h), written without branches so that the compiler vectorises them, locate
// every pixel's surface in the source and decide whether the source sees it, around a plain
// loop that reads the source's δ at the nearest samples. The last pass reads the texture
// bicubically where the source sees the surface and adds it, weighted, to the row's sums; interior
// taps go through one SSE2 path (baseline x86-64, so every level gives the same sums), border taps
// through the clamped scalar definition.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "fetch_backward.h"
#include "warp_rows_fast.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace stereocast::detail::fast {
namespace {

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

// For desired row y: (u, v), the surface's position in the source, and at[x], the index of
// the source's sample nearest it, or −1 where the pixel is a hole, its δ' is unknown or the
// position is behind the source or outside its image (BackProjection::locate, in floats).
STEREOCAST_ROW_BODY
void locate_row_body(const RowWarp& to_source, const float* __restrict delta_prime,
                     const std::uint8_t* __restrict holes, int n, int W, int H,
                     float* __restrict u_out, float* __restrict v_out,
                     std::int32_t* __restrict at) {
  const RowWarp k = to_source;
  const float right = float(W) - 0.5f, bottom = float(H) - 0.5f;
  const float last_column = float(W - 1), last_row = float(H - 1);
  STEREOCAST_ROW_LOOP_IVDEP
  for (int x = 0; x < n; ++x) {
    const float d = delta_prime[x];
    float hx, hy, hw;
    k.warp(x, d, hx, hy, hw);
    const float inv_w = 1.0f / hw;
    const float u = hx * inv_w, v = hy * inv_w;
    const bool inside = (holes[x] == 0) & known_delta(d) & (hw > 0) & (u > -0.5f) & (u < right) &
                        (v > -0.5f) & (v < bottom);
    const std::int32_t iu = std::int32_t(std::floor(clamp_to(u + 0.5f, 0.0f, last_column)));
    const std::int32_t iv = std::int32_t(std::floor(clamp_to(v + 0.5f, 0.0f, last_row)));
    at[x] = inside ? iv * W + iu : -1;
    u_out[x] = u;
    v_out[x] = v;
  }
}
STEREOCAST_ROW_KERNEL(locate_row)

// seen[x] = 1 where the source sees the surface it was located at: its own δ there (`own`,
// the sample at[x]), warped back, lands within the tolerance of the desired pixel
// (BackProjection::sees, in floats).
STEREOCAST_ROW_BODY
void sees_row_body(const BackWarp& from_source, const float* __restrict u,
                   const float* __restrict v, const std::int32_t* __restrict at,
                   const float* __restrict own, int n, int y, float tolerance_squared,
                   std::int32_t* __restrict seen) {
  const BackWarp b = from_source;
  const float yf = float(y);
  STEREOCAST_ROW_LOOP_IVDEP
  for (int x = 0; x < n; ++x) {
    const float d = own[x];
    const float qx = b.a00 * u[x] + b.a01 * v[x] + b.a02 + d * b.ex;
    const float qy = b.a10 * u[x] + b.a11 * v[x] + b.a12 + d * b.ey;
    const float qw = b.a20 * u[x] + b.a21 * v[x] + b.a22 + d * b.ez;
    const float inv_q = 1.0f / qw;
    const float du = qx * inv_q - float(x), dv = qy * inv_q - yf;
    seen[x] = (at[x] >= 0) & known_delta(d) & (qw > 0) & (du * du + dv * dv <= tolerance_squared);
  }
}
STEREOCAST_ROW_KERNEL(sees_row)

// Keys' cubic convolution weights (a = −0.5) for taps −1, 0, 1, 2 from floor(t), t ∈ [0, 1).
STEREOCAST_ROW_BODY void keys_weights(float t, float (&w)[4]) {
  const float s = 1 + t, r = 2 - t, q = 1 - t;
  w[0] = ((-0.5f * s + 2.5f) * s - 4.0f) * s + 2.0f;
  w[1] = (1.5f * t - 2.5f) * t * t + 1;
  w[2] = (1.5f * q - 2.5f) * q * q + 1;
  w[3] = ((-0.5f * r + 2.5f) * r - 4.0f) * r + 2.0f;
}

// The bicubic taps of every position of the row: its tap origin (x0, y0) = (⌊u⌋, ⌊v⌋) and
// Keys' weights across (w[0..3]) and down (w[4..7]). Positions located in the source are
// > −0.5 on both axes, so truncation of u + 1 gives the floor (and the baseline level calls
// no libm); the others are never read.
struct Taps {
  std::int32_t* x0;
  std::int32_t* y0;
  float* w[8];
};

STEREOCAST_ROW_BODY
void taps_row_body(const float* __restrict u, const float* __restrict v, int n, const Taps& taps) {
  const Taps t = taps;
  STEREOCAST_ROW_LOOP_IVDEP
  for (int x = 0; x < n; ++x) {
    const float cu = clamp_to(u[x], -1.0f, 1e8f), cv = clamp_to(v[x], -1.0f, 1e8f);
    const std::int32_t x0 = std::int32_t(cu + 1.0f) - 1, y0 = std::int32_t(cv + 1.0f) - 1;
    float wx[4], wy[4];
    keys_weights(cu - float(x0), wx);
    keys_weights(cv - float(y0), wy);
    t.x0[x] = x0;
    t.y0[x] = y0;
    for (int k = 0; k < 4; ++k) {
      t.w[k][x] = wx[k];
      t.w[4 + k][x] = wy[k];
    }
  }
}
STEREOCAST_ROW_KERNEL(taps_row)

// The bicubic sample of the RGB texture at (u, v), as sample_bicubic (resample.h): edge
// pixels repeated beyond the border.
inline void sample_clamped(const Image& texture, int x0, int y0, const float (&wx)[4],
                           const float (&wy)[4], float (&rgb)[3]) {
  const int W = texture.width(), H = texture.height();
  int xs[4];
  for (int i = 0; i < 4; ++i) xs[i] = 3 * std::clamp(x0 - 1 + i, 0, W - 1);
  rgb[0] = rgb[1] = rgb[2] = 0;
  for (int j = 0; j < 4; ++j) {
    const std::uint8_t* row = texture.row(std::clamp(y0 - 1 + j, 0, H - 1));
    float across[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c) across[c] += wx[i] * float(row[xs[i] + c]);
    for (int c = 0; c < 3; ++c) rgb[c] += wy[j] * across[c];
  }
}

// The same for taps that are all inside the texture: the four rows' twelve bytes are summed
// with the vertical weights first, then weighed horizontally, four lanes at a time.
inline void sample_interior(const std::uint8_t* first_tap, std::size_t stride, const float (&wx)[4],
                            const float (&wy)[4], float (&rgb)[3]) {
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  __m128 a0 = _mm_setzero_ps(), a1 = _mm_setzero_ps(), a2 = _mm_setzero_ps();
  for (int j = 0; j < 4; ++j) {
    const std::uint8_t* p = first_tap + std::size_t(j) * stride;
    std::int32_t tail;
    std::memcpy(&tail, p + 8, 4);
    const __m128i bytes = _mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)),
                                             _mm_cvtsi32_si128(tail));
    const __m128i lo = _mm_unpacklo_epi8(bytes, zero), hi = _mm_unpackhi_epi8(bytes, zero);
    const __m128 w = _mm_set1_ps(wy[j]);
    a0 = _mm_add_ps(a0, _mm_mul_ps(w, _mm_cvtepi32_ps(_mm_unpacklo_epi16(lo, zero))));
    a1 = _mm_add_ps(a1, _mm_mul_ps(w, _mm_cvtepi32_ps(_mm_unpackhi_epi16(lo, zero))));
    a2 = _mm_add_ps(a2, _mm_mul_ps(w, _mm_cvtepi32_ps(_mm_unpacklo_epi16(hi, zero))));
  }
  // Lanes: a0 = r0 g0 b0 r1, a1 = g1 b1 r2 g2, a2 = b2 r3 g3 b3.
  alignas(16) float s[12];
  _mm_store_ps(s, _mm_mul_ps(a0, _mm_setr_ps(wx[0], wx[0], wx[0], wx[1])));
  _mm_store_ps(s + 4, _mm_mul_ps(a1, _mm_setr_ps(wx[1], wx[1], wx[2], wx[2])));
  _mm_store_ps(s + 8, _mm_mul_ps(a2, _mm_setr_ps(wx[2], wx[3], wx[3], wx[3])));
  rgb[0] = (s[0] + s[3]) + (s[6] + s[9]);
  rgb[1] = (s[1] + s[4]) + (s[7] + s[10]);
  rgb[2] = (s[2] + s[5]) + (s[8] + s[11]);
#else
  float column[12] = {};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 12; ++i) column[i] += wy[j] * float(first_tap[std::size_t(j) * stride + i]);
  for (int c = 0; c < 3; ++c)
    rgb[c] = (wx[0] * column[c] + wx[1] * column[3 + c]) +
             (wx[2] * column[6 + c] + wx[3] * column[9 + c]);
#endif
}

}  // namespace

void fetch_backward(std::span<const FetchSource> sources, const View& desired, double visibility_px,
                    WarpedImage& out) {
  const int W = desired.width(), H = desired.height();
  thread_local std::vector<float> u_buffer, v_buffer, own_buffer, sums_buffer;
  thread_local std::vector<std::int32_t> at_buffer, seen_buffer;
  float* const u = thread_buffer(u_buffer, W);
  float* const v = thread_buffer(v_buffer, W);
  float* const sums = thread_buffer(sums_buffer, 4 * W);  // r, g, b, total weight per pixel
  float* const own = thread_buffer(own_buffer, W);
  std::int32_t* const at = thread_buffer(at_buffer, W);
  std::int32_t* const seen = thread_buffer(seen_buffer, W);
  thread_local std::vector<std::int32_t> origin_buffer;
  thread_local std::vector<float> weight_buffer;
  std::int32_t* const origins = thread_buffer(origin_buffer, 2 * W);
  float* const weights = thread_buffer(weight_buffer, 8 * W);
  Taps taps{origins, origins + W, {}};
  for (int k = 0; k < 8; ++k) taps.w[k] = weights + std::size_t(k) * std::size_t(W);
  std::vector<WarpPlan> to_source, from_source;
  for (const FetchSource& s : sources) {
    to_source.push_back(WarpPlan::create(desired, s.reference->view()));
    from_source.push_back(WarpPlan::create(s.reference->view(), desired));
  }
  const float tolerance_squared = float(visibility_px * visibility_px);
  for (int y = 0; y < H; ++y) {
    std::fill(sums, sums + 4 * W, 0.0f);
    for (std::size_t i = 0; i < sources.size(); ++i) {
      const Reference& ref = *sources[i].reference;
      const Image& texture = ref.colour();
      const int TW = texture.width(), TH = texture.height();
      locate_row(RowWarp(to_source[i], y), out.delta.row(y), out.holes.row(y), W, TW, TH, u, v, at);
      const float* source_delta = ref.delta().data();
      for (int x = 0; x < W; ++x) own[x] = at[x] >= 0 ? source_delta[at[x]] : kUnknownDelta;
      sees_row(BackWarp(from_source[i]), u, v, at, own, W, y, tolerance_squared, seen);
      taps_row(u, v, W, taps);
      const float weight = float(sources[i].weight);
      const std::size_t stride = std::size_t(3) * std::size_t(TW);
      for (int x = 0; x < W; ++x) {
        if (!seen[x]) continue;
        const int x0 = taps.x0[x], y0 = taps.y0[x];
        const float wx[4] = {taps.w[0][x], taps.w[1][x], taps.w[2][x], taps.w[3][x]};
        const float wy[4] = {taps.w[4][x], taps.w[5][x], taps.w[6][x], taps.w[7][x]};
        float rgb[3];
        if (x0 >= 1 && x0 + 2 < TW && y0 >= 1 && y0 + 2 < TH)
          sample_interior(texture.data() + std::size_t(y0 - 1) * stride + 3 * std::size_t(x0 - 1),
                          stride, wx, wy, rgb);
        else
          sample_clamped(texture, x0, y0, wx, wy, rgb);
        float* s = sums + 4 * x;
        s[0] += weight * rgb[0];
        s[1] += weight * rgb[1];
        s[2] += weight * rgb[2];
        s[3] += weight;
      }
    }
    std::uint8_t* colour = out.colour.row(y);
    for (int x = 0; x < W; ++x) {
      const float* s = sums + 4 * x;
      if (!(s[3] > 0)) continue;
      const float inv = 1.0f / s[3];
      for (int c = 0; c < 3; ++c)
        colour[3 * x + c] = std::uint8_t(int(clamp_to(s[c] * inv, 0.0f, 255.0f) + 0.5f));
    }
  }
}

}  // namespace stereocast::detail::fast
