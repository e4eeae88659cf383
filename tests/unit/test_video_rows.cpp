// The video profile's row loops (bitstream/src/video_rows.h) at every CPU level this machine
// can run, against their plain definitions, bit for bit: RGB rows from random 8-bit samples
// (limited-range and beyond it, so that both clips work), chroma rows of every length from 1,
// luma rows of even and odd length; δ rows with codes using more than 10 bits, masks read from
// unaligned bit offsets, every sample known and every sample unknown.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "../support/cpu_levels.h"
#include "stereocast/image.h"
#include "video_rows.h"

namespace stereocast {
namespace {

using bitstream_internal::plain_video_row_kernels;
using bitstream_internal::texture_row_scratch;
using bitstream_internal::video_row_kernels;

class VideoRows : public ::testing::TestWithParam<CpuLevel> {
 protected:
  void SetUp() override { force_cpu_level(GetParam()); }
  void TearDown() override { force_cpu_level(std::nullopt); }
};

std::vector<std::uint16_t> samples(std::mt19937& rng, int n, int max) {
  std::vector<std::uint16_t> s(static_cast<std::size_t>(n));
  for (std::uint16_t& v : s) {
    const int pick = int(rng() % 10);
    v = std::uint16_t(pick == 0 ? 0 : pick == 1 ? max : int(rng() % (max + 1)));
  }
  return s;
}

TEST_P(VideoRows, TextureRowsAreTheDefinitionsBits) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 400; ++trial) {
    const int cw = 1 + (trial < 40 ? trial : int(rng() % 400));
    const int w = 2 * cw - int(rng() % 2);  // an odd width crops the last chroma's second pixel
    const auto luma = samples(rng, w, 255), cb_k = samples(rng, cw, 255),
               cb_n = samples(rng, cw, 255), cr_k = samples(rng, cw, 255),
               cr_n = samples(rng, cw, 255);
    std::vector<std::uint8_t> want(3 * std::size_t(w)), got(want.size(), 0xAA);
    std::vector<std::int32_t> scratch(texture_row_scratch(cw, w));
    plain_video_row_kernels().texture_row(luma.data(), cb_k.data(), cb_n.data(), cr_k.data(),
                                          cr_n.data(), cw, w, scratch.data(), want.data());
    video_row_kernels().texture_row(luma.data(), cb_k.data(), cb_n.data(), cr_k.data(), cr_n.data(),
                                    cw, w, scratch.data(), got.data());
    ASSERT_EQ(got, want) << "trial " << trial << ", cw " << cw << ", w " << w;
  }
}

TEST_P(VideoRows, DeltaRowsAreTheDefinitionsBits) {
  std::mt19937 rng(22);
  std::vector<float> table(1024);
  for (std::size_t c = 0; c < table.size(); ++c) table[c] = 0.25f + 0.001f * float(c);
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + int(rng() % 700);
    const std::size_t first = rng() % 61;
    const auto codes = samples(rng, n, 65535);  // bits above the 10th must be ignored
    std::vector<std::uint8_t> mask((first + std::size_t(n) + 7) / 8);
    const int density = trial % 4;  // none, some, most, all unknown
    for (std::uint8_t& b : mask)
      b = density == 0   ? 0
          : density == 3 ? 0xFF
                         : std::uint8_t(rng() & (density == 1 ? rng() : 0xFF));
    std::vector<float> want(static_cast<std::size_t>(n)), got(want.size(), 7.0f);
    const std::uint32_t want_unknown = plain_video_row_kernels().delta_row(
        codes.data(), mask.data(), first, n, table.data(), want.data());
    const std::uint32_t got_unknown = video_row_kernels().delta_row(
        codes.data(), mask.data(), first, n, table.data(), got.data());
    ASSERT_EQ(got_unknown, want_unknown) << "trial " << trial;
    ASSERT_EQ(std::memcmp(got.data(), want.data(), want.size() * sizeof(float)), 0)
        << "trial " << trial;
    if (density == 3) {
      EXPECT_EQ(got_unknown, std::uint32_t(n));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(CpuLevels, VideoRows, ::testing::ValuesIn(test::levels_of_this_cpu()),
                         test::level_test_name);

}  // namespace
}  // namespace stereocast
