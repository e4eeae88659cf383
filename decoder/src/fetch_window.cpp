// See fetch_window.h. Where the surfaces are smooth, the taps of sixteen neighbouring desired
// pixels lie close together in the texture: their columns within a 64-byte span and their rows
// within two neighbours. Then each tap row is two 64-byte loads (a row and the one below),
// and each pixel's byte of a tap and channel one VBMI permute that indexes both (bit 6: the
// row below, for a pixel whose row origin is the group's + 1), which replaces the eight-pixel
// gathers (one per tap) that cost most of the fetch on the CPUs measured. The arithmetic is the
// per-pixel loop's, multiply for multiply and add for add, in the same order (the file is
// compiled with -ffp-contract=off), so the sums are bit for bit the same.
#include "fetch_window.h"

#include "keys_weights.h"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
// GCC 12 takes the "undefined" source operand of its own AVX-512 intrinsics (conversions,
// reductions) for an uninitialised variable.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#define STEREOCAST_FETCH_WINDOW 1
#endif

namespace stereocast::detail::fast {

#if defined(STEREOCAST_FETCH_WINDOW)
namespace {

#define STEREOCAST_VBMI_TARGET __attribute__((target("avx512f,avx512bw,avx512vbmi")))

// 64 bytes of the texture from `offset`, those past its end zero (a masked load reads none).
STEREOCAST_VBMI_TARGET inline __m512i load64(const std::uint8_t* data, std::size_t offset,
                                             std::size_t size) {
  const std::size_t left = size - offset;
  const __mmask64 mask = left >= 64 ? ~__mmask64{0} : (__mmask64{1} << left) - 1;
  return _mm512_maskz_loadu_epi8(mask, data + offset);
}

// The sixteen pixels' bytes at `index` + k (lane i's byte from `lower` at its index's low six
// bits, or from `upper` where bit 6 is set), as floats.
STEREOCAST_VBMI_TARGET inline __m512 tap(__m512i lower, __m512i upper, __m512i index, int k) {
  const __m512i at = _mm512_add_epi8(index, _mm512_set1_epi8(char(k)));
  const __m512i bytes = _mm512_permutex2var_epi8(lower, at, upper);
  return _mm512_cvtepi32_ps(_mm512_cvtepu8_epi32(_mm512_castsi512_si128(bytes)));
}

}  // namespace

bool fetch_window_available() { return cpu_has_avx512_vbmi(); }

STEREOCAST_VBMI_TARGET void accumulate_windowed(const Image& texture, bool bicubic,
                                                std::int32_t* seen, const float* u, const float* v,
                                                float weight, int n, const RowSums& sums) {
  const int W = texture.width(), H = texture.height();
  const std::uint8_t* data = texture.data();
  const std::size_t size = texture.size();
  const int reach = bicubic ? 1 : 0, taps = bicubic ? 4 : 2;
  // The span of tap origins one window holds: 3·(spread + taps) bytes <= 64.
  const int spread = 64 / 3 - taps;
  // As the gathers: taps inside the texture (the last row is no exception here).
  const __m512i first = _mm512_set1_epi32(reach);
  const __m512i last_x = _mm512_set1_epi32(W - taps + reach);
  const __m512i last_y = _mm512_set1_epi32(H - taps + reach);
  const __m512 w = _mm512_set1_ps(weight), one_f = _mm512_set1_ps(1.0f);
  const __m512i one = _mm512_set1_epi32(1);
  for (int x = 0; x + 16 <= n; x += 16) {
    const __m512i s = _mm512_loadu_si512(seen + x);
    const __mmask16 visible = _mm512_cmpgt_epi32_mask(s, _mm512_setzero_si512());
    if (!visible) continue;
    const __m512 fu = _mm512_maskz_mov_ps(visible, _mm512_loadu_ps(u + x));
    const __m512 fv = _mm512_maskz_mov_ps(visible, _mm512_loadu_ps(v + x));
    const __m512i x0 = _mm512_sub_epi32(_mm512_cvttps_epi32(_mm512_add_ps(fu, one_f)), one);
    const __m512i y0 = _mm512_sub_epi32(_mm512_cvttps_epi32(_mm512_add_ps(fv, one_f)), one);
    const __mmask16 inside =
        visible & _mm512_cmple_epi32_mask(first, x0) & _mm512_cmple_epi32_mask(x0, last_x) &
        _mm512_cmple_epi32_mask(first, y0) & _mm512_cmple_epi32_mask(y0, last_y);
    if (!inside) continue;
    const int x_min = _mm512_mask_reduce_min_epi32(inside, x0);
    const int y_min = _mm512_mask_reduce_min_epi32(inside, y0);
    const __m512i dx = _mm512_sub_epi32(x0, _mm512_set1_epi32(x_min));
    const __m512i dy = _mm512_sub_epi32(y0, _mm512_set1_epi32(y_min));
    const __mmask16 done = inside & _mm512_cmple_epi32_mask(dx, _mm512_set1_epi32(spread)) &
                           _mm512_cmple_epi32_mask(dy, one);
    if (!done) continue;
    // Each lane's byte of its first tap in the window: 3·dx, + 64 in the row below.
    const __m512i index32 =
        _mm512_add_epi32(_mm512_mullo_epi32(dx, _mm512_set1_epi32(3)), _mm512_slli_epi32(dy, 6));
    const __m512i index = _mm512_castsi128_si512(_mm512_cvtepi32_epi8(index32));
    // The window: taps + 1 rows from (x_min − reach, y_min − reach).
    __m512i rows[5];
    for (int r = 0; r <= taps; ++r) {
      const int row = y_min - reach + r < H ? y_min - reach + r : H - 1;
      rows[r] = load64(data, (std::size_t(row) * W + std::size_t(x_min - reach)) * 3, size);
    }
    const __m512 tx = _mm512_sub_ps(fu, _mm512_cvtepi32_ps(x0));
    const __m512 ty = _mm512_sub_ps(fv, _mm512_cvtepi32_ps(y0));
    __m512 rgb[3];
    if (bicubic) {
      __m512 wx[4], wy[4];
      keys_weights(tx, wx);
      keys_weights(ty, wy);
      for (int c = 0; c < 3; ++c) {
        __m512 column[4];
        for (int i = 0; i < 4; ++i) {
          column[i] = _mm512_setzero_ps();
          for (int j = 0; j < 4; ++j)
            column[i] = _mm512_add_ps(
                column[i], _mm512_mul_ps(wy[j], tap(rows[j], rows[j + 1], index, 3 * i + c)));
        }
        rgb[c] = _mm512_add_ps(
            _mm512_add_ps(_mm512_mul_ps(wx[0], column[0]), _mm512_mul_ps(wx[1], column[1])),
            _mm512_add_ps(_mm512_mul_ps(wx[2], column[2]), _mm512_mul_ps(wx[3], column[3])));
      }
    } else {
      const __m512 wx0 = _mm512_sub_ps(one_f, tx), wx1 = tx;
      const __m512 wy0 = _mm512_sub_ps(one_f, ty), wy1 = ty;
      for (int c = 0; c < 3; ++c) {
        const __m512 top = _mm512_add_ps(_mm512_mul_ps(wx0, tap(rows[0], rows[1], index, c)),
                                         _mm512_mul_ps(wx1, tap(rows[0], rows[1], index, 3 + c)));
        const __m512 bottom =
            _mm512_add_ps(_mm512_mul_ps(wx0, tap(rows[1], rows[2], index, c)),
                          _mm512_mul_ps(wx1, tap(rows[1], rows[2], index, 3 + c)));
        rgb[c] = _mm512_add_ps(_mm512_mul_ps(wy0, top), _mm512_mul_ps(wy1, bottom));
      }
    }
    _mm512_storeu_si512(seen + x, _mm512_mask_mov_epi32(s, done, _mm512_setzero_si512()));
    float* out[3] = {sums.r + x, sums.g + x, sums.b + x};
    for (int c = 0; c < 3; ++c)
      _mm512_mask_storeu_ps(out[c], done,
                            _mm512_add_ps(_mm512_loadu_ps(out[c]), _mm512_mul_ps(w, rgb[c])));
    _mm512_mask_storeu_ps(sums.total + x, done, _mm512_add_ps(_mm512_loadu_ps(sums.total + x), w));
  }
}
#else
bool fetch_window_available() { return false; }
void accumulate_windowed(const Image&, bool, std::int32_t*, const float*, const float*, float, int,
                         const RowSums&) {}
#endif

}  // namespace stereocast::detail::fast
