// RGB pixels through one 256-entry table per channel, in place: the exposure corrections
// (exposure.cpp moves a reference to the common exposure, view_synthesis.cpp an eye image to
// its view's), each a full pass over an image, per unit and per eye.
//
// The baseline copy looks each byte up. Where the CPU has AVX-512 VBMI (byte permutes that
// index two registers, Ice Lake and Zen 4 on), 64 bytes go at a time: a channel's table is
// four registers, the entry of a byte the permute of its low seven bits in the table's lower
// or upper half, chosen by its top bit, and in an interleaved row each byte position of a
// 192-byte block (64 pixels, three registers) has a fixed channel, which selects among the
// three channels' lookups. The same entries either way: test_row_kernels checks the bits.
#include <cassert>
#include <cstddef>
#include <cstdint>

#include "row_kernels.h"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#define STEREOCAST_VBMI 1
#endif

namespace stereocast::detail::fast {
namespace {

STEREOCAST_ROW_BODY
void map_colours_body(const ChannelTables& tables, std::uint8_t* __restrict rgb,
                      std::size_t pixels) {
  for (std::size_t i = 0; i < pixels; ++i, rgb += 3) {  // per pixel: no modulo per byte
    rgb[0] = tables[0][rgb[0]];
    rgb[1] = tables[1][rgb[1]];
    rgb[2] = tables[2][rgb[2]];
  }
}

#if defined(STEREOCAST_VBMI)
[[gnu::target("avx512f,avx512bw,avx512vbmi")]] void map_colours_vbmi(const ChannelTables& tables,
                                                                     std::uint8_t* rgb,
                                                                     std::size_t pixels) {
  __m512i table[3][4];
  for (int c = 0; c < 3; ++c)
    for (int q = 0; q < 4; ++q) table[c][q] = _mm512_loadu_si512(tables[c].data() + 64 * q);
  // channel[j][c]: the bytes of a block's register j that are channel c.
  __mmask64 channel[3][3] = {};
  for (int j = 0; j < 3; ++j)
    for (int p = 0; p < 64; ++p) channel[j][(64 * j + p) % 3] |= __mmask64{1} << p;
  const std::size_t blocks = pixels / 64;
  for (std::size_t b = 0; b < blocks; ++b) {
    std::uint8_t* const block = rgb + 192 * b;
    for (int j = 0; j < 3; ++j) {
      const __m512i v = _mm512_loadu_si512(block + 64 * j);
      const __mmask64 upper = _mm512_movepi8_mask(v);  // top bit set: entries 128-255
      __m512i out = v;
      for (int c = 0; c < 3; ++c) {
        const __m512i lo = _mm512_permutex2var_epi8(table[c][0], v, table[c][1]);
        const __m512i hi = _mm512_permutex2var_epi8(table[c][2], v, table[c][3]);
        out = _mm512_mask_mov_epi8(out, channel[j][c], _mm512_mask_blend_epi8(upper, lo, hi));
      }
      _mm512_storeu_si512(block + 64 * j, out);
    }
  }
  map_colours_body(tables, rgb + 192 * blocks, pixels - 64 * blocks);
}
#endif

}  // namespace

void init_colour_row_kernels(RowKernels& table, CpuLevel level) {
  STEREOCAST_FILL_ROW_KERNEL(table, map_colours, level);
#if defined(STEREOCAST_VBMI)
  if (level >= CpuLevel::kX86_64_v4 && cpu_has_avx512_vbmi()) table.map_colours = map_colours_vbmi;
#endif
}

}  // namespace stereocast::detail::fast

namespace stereocast::detail {

void map_colours(const ChannelTables& tables, Image& image) {
  assert(image.channels() == 3);
  fast::row_kernels().map_colours(tables, image.data(), image.size() / 3);
}

}  // namespace stereocast::detail
