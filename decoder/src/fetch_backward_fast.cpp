// The fast twin of the backward colour fetch (fetch_backward.h), in single precision.
//
// Each desired row is done in passes per source. Two row kernels compiled per CPU level
// (row_kernels.h), written without branches so that the compiler vectorises them, locate
// every pixel's surface in the source and decide whether the source sees it, around a loop
// that reads the source's δ at the nearest samples. The last pass reads the texture
// (bicubically or bilinearly) where the source sees the surface and adds it, weighted, to the
// row's sums: where the CPU has AVX-512 VBMI, sixteen pixels at a time whose taps lie in one
// window of the texture (fetch_window.cpp); where it has AVX2, the pixels whose taps all lie
// inside the texture eight at a time by gathers; the others (and every pixel on other CPUs)
// one at a time with the taps clamped to the border, in the same arithmetic, so that every
// level gives the same image.
#include <algorithm>
#include <cmath>
#include <vector>

#include "fetch_backward.h"
#include "fetch_window.h"
#include "keys_weights.h"
#include "row_kernels.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace stereocast::detail::fast {

namespace {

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

// A located position's tap origin (x0, y0) = (⌊u⌋, ⌊v⌋) and the weights across and down:
// Keys' for taps x0 − 1 .. x0 + 2, or for bilinear interpolation 1 − t and t for taps x0,
// x0 + 1 (the first two). A located position is > −0.5 on both axes, so truncation of u + 1
// gives the floor (and the baseline level calls no libm).
struct Taps {
  int x0, y0;
  float wx[4], wy[4];
  Taps(float u, float v, bool bicubic) : x0(int(u + 1.0f) - 1), y0(int(v + 1.0f) - 1) {
    const float tx = u - float(x0), ty = v - float(y0);
    if (bicubic) {
      keys_weights(tx, wx);
      keys_weights(ty, wy);
    } else {
      wx[0] = 1 - tx, wx[1] = tx, wx[2] = wx[3] = 0;
      wy[0] = 1 - ty, wy[1] = ty, wy[2] = wy[3] = 0;
    }
  }
};

// The per-pixel definitions of the two filters, in the order of arithmetic the gathered
// path repeats: bicubic sums each tap column down (rows in order), weighs the columns and adds
// them in pairs; bilinear interpolates across the top and the bottom row, then down. Taps
// outside the texture repeat its edge pixels.
void sample_bicubic(const Image& texture, int x0, int y0, const float (&wx)[4],
                    const float (&wy)[4], float (&rgb)[3]) {
  const int W = texture.width(), H = texture.height();
  const std::uint8_t* rows[4];
  int xs[4];
  for (int k = 0; k < 4; ++k) {
    rows[k] = texture.row(std::clamp(y0 - 1 + k, 0, H - 1));
    xs[k] = 3 * std::clamp(x0 - 1 + k, 0, W - 1);
  }
  for (int c = 0; c < 3; ++c) {
    float column[4];
    for (int i = 0; i < 4; ++i) {
      float sum = 0;
      for (int j = 0; j < 4; ++j) sum += wy[j] * float(rows[j][xs[i] + c]);
      column[i] = sum;
    }
    rgb[c] = (wx[0] * column[0] + wx[1] * column[1]) + (wx[2] * column[2] + wx[3] * column[3]);
  }
}

void sample_bilinear(const Image& texture, int x0, int y0, const float (&wx)[4],
                     const float (&wy)[4], float (&rgb)[3]) {
  const int W = texture.width(), H = texture.height();
  const std::uint8_t* top = texture.row(std::clamp(y0, 0, H - 1));
  const std::uint8_t* bottom = texture.row(std::clamp(y0 + 1, 0, H - 1));
  const int left = 3 * std::clamp(x0, 0, W - 1), right = 3 * std::clamp(x0 + 1, 0, W - 1);
  for (int c = 0; c < 3; ++c) {
    const float t = wx[0] * float(top[left + c]) + wx[1] * float(top[right + c]);
    const float b = wx[0] * float(bottom[left + c]) + wx[1] * float(bottom[right + c]);
    rgb[c] = wy[0] * t + wy[1] * b;
  }
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define STEREOCAST_FETCH_GATHERS 1

// The three channels of eight gathered pixels (four bytes each, the fourth another pixel's).
__attribute__((target("avx2"))) inline void channels(__m256i pixels, __m256& r, __m256& g,
                                                     __m256& b) {
  const __m256i byte = _mm256_set1_epi32(0xff);
  r = _mm256_cvtepi32_ps(_mm256_and_si256(pixels, byte));
  g = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(pixels, 8), byte));
  b = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(pixels, 16), byte));
}

__attribute__((target("avx2"))) inline __m256i gather(const std::uint8_t* texture, __m256i offset,
                                                      __m256i mask) {
  return _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), reinterpret_cast<const int*>(texture),
                                     offset, mask, 1);
}

// Adds the interior pixels the source sees, eight at a time, to `sums`, in the arithmetic of
// Taps, sample_bicubic and sample_bilinear (multiplies and adds, no fused multiply-add, as the
// per-pixel code is compiled), so that every level gives the same sums; clears their `seen`,
// leaving the per-pixel loop the others.
__attribute__((target("avx2"))) void accumulate_gathered(const Image& texture, bool bicubic,
                                                         std::int32_t* seen, const float* u,
                                                         const float* v, float weight, int n,
                                                         const RowSums& sums) {
  const int W = texture.width(), H = texture.height();
  const std::uint8_t* data = texture.data();
  const __m256i stride = _mm256_set1_epi32(3 * W);
  const __m256 w = _mm256_set1_ps(weight);
  // Lanes whose taps all lie inside the texture, and not on its last row (a gather reads four
  // bytes for a three-byte pixel, which stays inside the image only before its last pixel):
  // reach <= x0 <= last_x and reach <= y0 <= last_y. The others are the per-pixel loop's.
  const int reach = bicubic ? 1 : 0;  // taps before the origin
  const __m256i first = _mm256_set1_epi32(reach);
  const __m256i last_x = _mm256_set1_epi32(bicubic ? W - 3 : W - 2);
  const __m256i last_y = _mm256_set1_epi32(bicubic ? H - 4 : H - 3);
  const __m256i one = _mm256_set1_epi32(1);
  for (int x = 0; x + 8 <= n; x += 8) {
    const __m256i s = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(seen + x));
    const __m256i visible = _mm256_cmpgt_epi32(s, _mm256_setzero_si256());
    if (_mm256_testz_si256(visible, visible)) continue;
    // Lanes the source does not see may hold anything: they are masked below.
    const __m256 fu = _mm256_and_ps(_mm256_loadu_ps(u + x), _mm256_castsi256_ps(visible));
    const __m256 fv = _mm256_and_ps(_mm256_loadu_ps(v + x), _mm256_castsi256_ps(visible));
    const __m256 one_f = _mm256_set1_ps(1.0f);
    const __m256i x0 = _mm256_sub_epi32(_mm256_cvttps_epi32(_mm256_add_ps(fu, one_f)), one);
    const __m256i y0 = _mm256_sub_epi32(_mm256_cvttps_epi32(_mm256_add_ps(fv, one_f)), one);
    const __m256i outside = _mm256_or_si256(
        _mm256_or_si256(_mm256_cmpgt_epi32(first, x0), _mm256_cmpgt_epi32(x0, last_x)),
        _mm256_or_si256(_mm256_cmpgt_epi32(first, y0), _mm256_cmpgt_epi32(y0, last_y)));
    const __m256i inside = _mm256_andnot_si256(outside, visible);
    if (_mm256_testz_si256(inside, inside)) continue;
    const __m256 tx = _mm256_sub_ps(fu, _mm256_cvtepi32_ps(x0));
    const __m256 ty = _mm256_sub_ps(fv, _mm256_cvtepi32_ps(y0));
    const __m256i origin = _mm256_add_epi32(
        _mm256_mullo_epi32(_mm256_sub_epi32(y0, _mm256_set1_epi32(reach)), stride),
        _mm256_mullo_epi32(_mm256_sub_epi32(x0, _mm256_set1_epi32(reach)), _mm256_set1_epi32(3)));
    __m256 rgb[3];
    if (bicubic) {
      __m256 wx[4], wy[4], column[4][3];
      keys_weights(tx, wx);
      keys_weights(ty, wy);
      for (int i = 0; i < 4; ++i) {
        for (int c = 0; c < 3; ++c) column[i][c] = _mm256_setzero_ps();
        for (int j = 0; j < 4; ++j) {
          const __m256i at = _mm256_add_epi32(
              origin, _mm256_add_epi32(_mm256_mullo_epi32(_mm256_set1_epi32(j), stride),
                                       _mm256_set1_epi32(3 * i)));
          __m256 ch[3];
          channels(gather(data, at, inside), ch[0], ch[1], ch[2]);
          for (int c = 0; c < 3; ++c)
            column[i][c] = _mm256_add_ps(column[i][c], _mm256_mul_ps(wy[j], ch[c]));
        }
      }
      for (int c = 0; c < 3; ++c)
        rgb[c] = _mm256_add_ps(
            _mm256_add_ps(_mm256_mul_ps(wx[0], column[0][c]), _mm256_mul_ps(wx[1], column[1][c])),
            _mm256_add_ps(_mm256_mul_ps(wx[2], column[2][c]), _mm256_mul_ps(wx[3], column[3][c])));
    } else {
      const __m256 wx0 = _mm256_sub_ps(one_f, tx), wx1 = tx;
      const __m256 wy0 = _mm256_sub_ps(one_f, ty), wy1 = ty;
      const __m256i three = _mm256_set1_epi32(3);
      __m256 tl[3], tr[3], bl[3], br[3];
      channels(gather(data, origin, inside), tl[0], tl[1], tl[2]);
      channels(gather(data, _mm256_add_epi32(origin, three), inside), tr[0], tr[1], tr[2]);
      channels(gather(data, _mm256_add_epi32(origin, stride), inside), bl[0], bl[1], bl[2]);
      channels(gather(data, _mm256_add_epi32(_mm256_add_epi32(origin, stride), three), inside),
               br[0], br[1], br[2]);
      for (int c = 0; c < 3; ++c) {
        const __m256 top = _mm256_add_ps(_mm256_mul_ps(wx0, tl[c]), _mm256_mul_ps(wx1, tr[c]));
        const __m256 bottom = _mm256_add_ps(_mm256_mul_ps(wx0, bl[c]), _mm256_mul_ps(wx1, br[c]));
        rgb[c] = _mm256_add_ps(_mm256_mul_ps(wy0, top), _mm256_mul_ps(wy1, bottom));
      }
    }
    // The lanes done here are no longer the per-pixel loop's.
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(seen + x), _mm256_andnot_si256(inside, s));
    const __m256 keep = _mm256_castsi256_ps(inside);
    float* out[3] = {sums.r + x, sums.g + x, sums.b + x};
    for (int c = 0; c < 3; ++c)
      _mm256_storeu_ps(out[c], _mm256_add_ps(_mm256_loadu_ps(out[c]),
                                             _mm256_and_ps(keep, _mm256_mul_ps(w, rgb[c]))));
    _mm256_storeu_ps(sums.total + x,
                     _mm256_add_ps(_mm256_loadu_ps(sums.total + x), _mm256_and_ps(keep, w)));
  }
}

// gather_own_delta for the first multiple of eight pixels; returns how many it did.
__attribute__((target("avx2"))) int gather_own_delta_avx2(const float* source_delta,
                                                          const std::int32_t* at, int n,
                                                          float* own) {
  const __m256 unknown = _mm256_set1_ps(kUnknownDelta);
  int x = 0;
  for (; x + 8 <= n; x += 8) {
    const __m256i index = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(at + x));
    const __m256i valid = _mm256_cmpgt_epi32(index, _mm256_set1_epi32(-1));
    _mm256_storeu_ps(own + x, _mm256_mask_i32gather_ps(unknown, source_delta, index,
                                                       _mm256_castsi256_ps(valid), 4));
  }
  return x;
}
#endif

// The source's δ at the samples `at` (kUnknownDelta where −1), from `x` on.
void gather_own_delta_from(int x, const float* source_delta, const std::int32_t* at, int n,
                           float* own) {
  for (; x < n; ++x) own[x] = at[x] >= 0 ? source_delta[at[x]] : kUnknownDelta;
}
void gather_own_delta_body(const float* source_delta, const std::int32_t* at, int n, float* own) {
  gather_own_delta_from(0, source_delta, at, n, own);
}

// The row's colours from its sums: each pixel some source sees gets the weighted mean, rounded
// and clamped to a byte; the others keep the colour they have (the forward warp's).
STEREOCAST_ROW_BODY
void resolve_row_body(const float* __restrict r, const float* __restrict g,
                      const float* __restrict b, const float* __restrict total, int n,
                      std::uint8_t* __restrict colour) {
  STEREOCAST_ROW_LOOP_IVDEP
  for (int x = 0; x < n; ++x) {
    const bool seen = total[x] > 0;
    const float inv = 1.0f / (seen ? total[x] : 1.0f);
    const float rgb[3] = {r[x], g[x], b[x]};
    for (int c = 0; c < 3; ++c) {
      const std::uint8_t mean = std::uint8_t(int(clamp_to(rgb[c] * inv, 0.0f, 255.0f) + 0.5f));
      colour[3 * x + c] = seen ? mean : colour[3 * x + c];
    }
  }
}

// Adds what the source shows at every pixel it sees to `sums`, one pixel at a time.
void accumulate_body(const Image& texture, bool bicubic, std::int32_t* seen, const float* u,
                     const float* v, float weight, int n, const RowSums& sums) {
  for (int x = 0; x < n; ++x) {
    if (!seen[x]) continue;
    const Taps t(u[x], v[x], bicubic);
    float rgb[3];
    if (bicubic)
      sample_bicubic(texture, t.x0, t.y0, t.wx, t.wy, rgb);
    else
      sample_bilinear(texture, t.x0, t.y0, t.wx, t.wy, rgb);
    sums.add(x, weight, rgb);
  }
}

#if defined(STEREOCAST_FETCH_GATHERS)
// The x86-64-v3 entries: the AVX2 gathers, then the per-pixel loop for what they left.
void gather_own_delta_with_gathers(const float* source_delta, const std::int32_t* at, int n,
                                   float* own) {
  gather_own_delta_from(gather_own_delta_avx2(source_delta, at, n, own), source_delta, at, n, own);
}
void accumulate_with_gathers(const Image& texture, bool bicubic, std::int32_t* seen, const float* u,
                             const float* v, float weight, int n, const RowSums& sums) {
  accumulate_gathered(texture, bicubic, seen, u, v, weight, n, sums);  // clears what it did
  accumulate_body(texture, bicubic, seen, u, v, weight, n, sums);
}
// The x86-64-v4 entry where the CPU has AVX-512 VBMI: windows of the texture, then the same.
void accumulate_with_windows(const Image& texture, bool bicubic, std::int32_t* seen, const float* u,
                             const float* v, float weight, int n, const RowSums& sums) {
  accumulate_windowed(texture, bicubic, seen, u, v, weight, n, sums);  // clears what it did
  accumulate_with_gathers(texture, bicubic, seen, u, v, weight, n, sums);
}
#endif

}  // namespace

void fetch_backward(std::span<const FetchSource> sources, const View& desired, double visibility_px,
                    FetchFilter filter, WarpedImage& out) {
  const int W = desired.width(), H = desired.height();
  thread_local std::vector<float> u_buffer, v_buffer, own_buffer, sums_buffer;
  thread_local std::vector<std::int32_t> at_buffer, seen_buffer;
  float* const u = thread_buffer(u_buffer, W);
  float* const v = thread_buffer(v_buffer, W);
  float* const own = thread_buffer(own_buffer, W);
  std::int32_t* const at = thread_buffer(at_buffer, W);
  std::int32_t* const seen = thread_buffer(seen_buffer, W);
  float* const sum_planes = thread_buffer(sums_buffer, 4 * W);
  const RowSums sums{sum_planes, sum_planes + W, sum_planes + 2 * W, sum_planes + 3 * W};
  std::vector<WarpPlan> to_source, from_source;
  for (const FetchSource& s : sources) {
    to_source.push_back(WarpPlan::create(desired, s.reference->view()));
    from_source.push_back(WarpPlan::create(s.reference->view(), desired));
  }
  const bool bicubic = filter == FetchFilter::kBicubic;
  const RowKernels& kernels = row_kernels();
  const float tolerance_squared = float(visibility_px * visibility_px);
  for (int y = 0; y < H; ++y) {
    std::fill(sum_planes, sum_planes + 4 * W, 0.0f);
    for (std::size_t i = 0; i < sources.size(); ++i) {
      const Reference& ref = *sources[i].reference;
      const int TW = ref.view().width(), TH = ref.view().height();
      kernels.locate_row(RowWarp(to_source[i], y), out.delta.row(y), out.holes.row(y), W, TW, TH, u,
                         v, at);
      kernels.gather_own_delta(ref.delta().data(), at, W, own);
      kernels.sees_row(BackWarp(from_source[i]), u, v, at, own, W, y, tolerance_squared, seen);
      kernels.accumulate(ref.colour(), bicubic, seen, u, v, float(sources[i].weight), W, sums);
    }
    kernels.resolve_row(sums.r, sums.g, sums.b, sums.total, W, out.colour.row(y));
  }
}

void init_fetch_row_kernels(RowKernels& table, CpuLevel level) {
  STEREOCAST_FILL_ROW_KERNEL(table, locate_row, level);
  STEREOCAST_FILL_ROW_KERNEL(table, sees_row, level);
  STEREOCAST_FILL_ROW_KERNEL(table, resolve_row, level);
  table.gather_own_delta = gather_own_delta_body;
  table.accumulate = accumulate_body;
#if defined(STEREOCAST_FETCH_GATHERS)
  if (level >= CpuLevel::kX86_64_v3) {
    table.gather_own_delta = gather_own_delta_with_gathers;
    table.accumulate = accumulate_with_gathers;
  }
  if (level >= CpuLevel::kX86_64_v4 && fetch_window_available())
    table.accumulate = accumulate_with_windows;
#endif
}

}  // namespace stereocast::detail::fast
