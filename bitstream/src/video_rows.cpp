// See video_rows.h. The fast rows are straight loops, one element width each, that the
// compiler vectorises at every level; the plain ones compute each pixel on its own.
#include "video_rows.h"

#include <algorithm>
#include <cstring>

#include "stereocast/image.h"

namespace stereocast::bitstream_internal {
namespace {

// BT.709 (Kr = 0.2126, Kb = 0.0722) for limited-range 8-bit samples, as integers of 2^-13:
// 255/219, 2(1−Kr)·255/224, 2Kb(1−Kb)/Kg·255/224, 2Kr(1−Kr)/Kg·255/224, 2(1−Kb)·255/224.
constexpr int kY = 9539, kRv = 14686, kGu = 1747, kGv = 4366, kBu = 17305;

// One channel of spec §13.5's matrix from the luma term and the chroma terms, clipped.
inline std::uint8_t channel(int sum) {
  const int v = (sum + (1 << 16)) >> 17;
  return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
}

// ---- The definitions: each pixel from its own samples.

void texture_row_plain(const std::uint16_t* luma, const std::uint16_t* cb_k,
                       const std::uint16_t* cb_n, const std::uint16_t* cr_k,
                       const std::uint16_t* cr_n, int cw, int w, std::int32_t*, std::uint8_t* rgb) {
  for (int x = 0; x < w; ++x) {
    // Vertically 3/4 of the chroma row k and 1/4 of its neighbour n (×4); horizontally
    // co-sited with even columns, the mean of two neighbours at odd ones (×4 again); then
    // centred (128 × 16 = 2048).
    const int j = x >> 1, jr = std::min(j + 1, cw - 1);
    const auto at = [&](const std::uint16_t* k, const std::uint16_t* n, int i) {
      return 3 * k[i] + n[i];
    };
    const int u = (x & 1) ? 2 * (at(cb_k, cb_n, j) + at(cb_k, cb_n, jr)) - 2048
                          : 4 * at(cb_k, cb_n, j) - 2048;
    const int v = (x & 1) ? 2 * (at(cr_k, cr_n, j) + at(cr_k, cr_n, jr)) - 2048
                          : 4 * at(cr_k, cr_n, j) - 2048;
    const int yv = kY * 16 * (luma[x] - 16);
    rgb[3 * x + 0] = channel(yv + kRv * v);
    rgb[3 * x + 1] = channel(yv - kGu * u - kGv * v);
    rgb[3 * x + 2] = channel(yv + kBu * u);
  }
}

std::uint32_t delta_row_plain(const std::uint16_t* codes, const std::uint8_t* mask,
                              std::size_t first, int n, const float* table, float* out) {
  std::uint32_t unknown = 0;
  for (int x = 0; x < n; ++x) {
    const std::size_t i = first + static_cast<std::size_t>(x);
    const bool is_unknown = (mask[i / 8] >> (7 - i % 8)) & 1u;
    unknown += is_unknown;
    // The decoder's samples have 10 bits: the table covers every code.
    out[x] = is_unknown ? kUnknownDelta : table[codes[x] & 1023];
  }
  return unknown;
}

// ---- The fast rows: the chroma per chroma sample, then per pixel, the matrix into planar
// bytes, then the bytes interleaved (with the three-byte stores in the matrix's loop, the
// compiler vectorises neither).

STEREOCAST_ROW_BODY
void texture_row_body(const std::uint16_t* __restrict luma, const std::uint16_t* __restrict cb_k,
                      const std::uint16_t* __restrict cb_n, const std::uint16_t* __restrict cr_k,
                      const std::uint16_t* __restrict cr_n, int cw, int w,
                      std::int32_t* __restrict scratch, std::uint8_t* __restrict rgb) {
  std::int32_t* const cb4 = scratch;
  std::int32_t* const cr4 = scratch + cw;
  std::int32_t* const u = scratch + 2 * cw;
  std::int32_t* const v = scratch + 4 * cw;
  std::uint8_t* const planar = reinterpret_cast<std::uint8_t*>(scratch + 6 * cw);
  STEREOCAST_ROW_LOOP_IVDEP
  for (int i = 0; i < cw; ++i) {
    cb4[i] = 3 * cb_k[i] + cb_n[i];
    cr4[i] = 3 * cr_k[i] + cr_n[i];
  }
  const int last = cw - 1;
  STEREOCAST_ROW_LOOP_IVDEP
  for (int j = 0; j < last; ++j) {
    u[2 * j] = 4 * cb4[j] - 2048;
    u[2 * j + 1] = 2 * (cb4[j] + cb4[j + 1]) - 2048;
    v[2 * j] = 4 * cr4[j] - 2048;
    v[2 * j + 1] = 2 * (cr4[j] + cr4[j + 1]) - 2048;
  }
  u[2 * last] = u[2 * last + 1] = 4 * cb4[last] - 2048;
  v[2 * last] = v[2 * last + 1] = 4 * cr4[last] - 2048;
  std::uint8_t* const r = planar;
  std::uint8_t* const g = planar + w;
  std::uint8_t* const b = planar + 2 * w;
  STEREOCAST_ROW_LOOP_IVDEP
  for (int x = 0; x < w; ++x) {
    const int yv = kY * 16 * (luma[x] - 16);
    r[x] = channel(yv + kRv * v[x]);
    g[x] = channel(yv - kGu * u[x] - kGv * v[x]);
    b[x] = channel(yv + kBu * u[x]);
  }
  STEREOCAST_ROW_LOOP_IVDEP
  for (int x = 0; x < w; ++x) {
    rgb[3 * x + 0] = r[x];
    rgb[3 * x + 1] = g[x];
    rgb[3 * x + 2] = b[x];
  }
}

STEREOCAST_ROW_BODY
std::uint32_t delta_row_body(const std::uint16_t* __restrict codes,
                             const std::uint8_t* __restrict mask, std::size_t first, int n,
                             const float* __restrict table, float* __restrict out) {
  std::uint32_t unknown = 0;
  int x = 0;
  if ((first & 7) == 0) {  // rows of a multiple of 8 samples: eight samples per mask byte
    const std::uint8_t* const bytes = mask + first / 8;
    for (; x + 8 <= n; x += 8) {
      const std::uint32_t byte = bytes[x / 8];
      unknown += std::uint32_t(__builtin_popcount(byte));
      for (int k = 0; k < 8; ++k)
        out[x + k] = (byte >> (7 - k)) & 1u ? kUnknownDelta : table[codes[x + k] & 1023];
    }
  }
  STEREOCAST_ROW_LOOP_IVDEP
  for (; x < n; ++x) {
    const std::size_t i = first + static_cast<std::size_t>(x);
    const std::uint32_t bit = (mask[i >> 3] >> (7 - (i & 7))) & 1u;
    unknown += bit;
    out[x] = bit ? kUnknownDelta : table[codes[x] & 1023];
  }
  return unknown;
}

VideoRowKernels table_for(CpuLevel level) {
  VideoRowKernels table{};
  STEREOCAST_FILL_ROW_KERNEL(table, texture_row, level);
  STEREOCAST_FILL_ROW_KERNEL(table, delta_row, level);
  return table;
}

}  // namespace

const VideoRowKernels& video_row_kernels() {
  return detail::table_at_level<VideoRowKernels, table_for>();
}

const VideoRowKernels& plain_video_row_kernels() {
  static const VideoRowKernels table{texture_row_plain, delta_row_plain};
  return table;
}

}  // namespace stereocast::bitstream_internal
