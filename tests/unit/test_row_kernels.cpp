// Every entry of the row-kernel table (decoder/src/row_kernels.h) at every CPU level this
// machine can run, against the baseline entry, in the manner of dav1d's checkasm: random rows
// with the edge values (unknown, negative, zero, infinite, huge and tiny δ; holes; samples
// behind the view; positions outside the image), outputs compared bit for bit. The level
// copies are one loop compiled for other instructions, with no fused multiply-add, and the
// AVX2 gathers use the per-pixel arithmetic: a level that gives another bit is a compiler or
// kernel bug. (The whole warps against the plain kernels are test_warp_fast's.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "../support/cpu_levels.h"
#include "fetch_window.h"
#include "row_kernels.h"
#include "warp_facet_cells_fast.h"

namespace stereocast::detail::fast {

namespace {

constexpr int kN = 203;  // not a multiple of any vector width: the loops' tails run too

// A row of δ within ±spread/2 of `scale`, with the edge values sprinkled in.
std::vector<float> random_delta(std::mt19937& rng, float scale, float spread = 1.0f) {
  std::uniform_real_distribution<float> unit(0, 1);
  const float edge[] = {kUnknownDelta, -1.0f, 0.0f, INFINITY, 1e30f, 1e-30f};
  std::vector<float> d(kN);
  for (float& v : d)
    v = unit(rng) < 0.08f ? edge[rng() % 6] : scale * (1 + spread * (unit(rng) - 0.5f));
  return d;
}

// A reference and a desired view near, or far from, it, possibly turned away.
std::pair<View, View> random_views(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1, 1);
  const Mat3 K = Mat3::from_rows({200, 0, 100}, {0, 200, 60}, {0, 0, 1});
  const View ref = View::from_krc(K, Mat3::identity(), {0, 0, 0}, kN, 120).value();
  const double yaw = rng() % 4 == 0 ? 2.5 * unit(rng) : 0.2 * unit(rng);
  const Mat3 R = Mat3::from_rows({std::cos(yaw), 0, -std::sin(yaw)}, {0, 1, 0},
                                 {std::sin(yaw), 0, std::cos(yaw)});
  const double s = rng() % 2 ? 0.05 : 3.0;
  const View desired =
      View::from_krc(K, R, Vec3{unit(rng), unit(rng), unit(rng)} * s, kN, 120).value();
  return {ref, desired};
}

WarpPlan random_plan(std::mt19937& rng) {
  const auto [ref, desired] = random_views(rng);
  return WarpPlan::create(ref, desired);
}

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

class RowKernelLevels : public ::testing::TestWithParam<CpuLevel> {
 protected:
  static const RowKernels& at(CpuLevel level) {
    force_cpu_level(level);
    return row_kernels();
  }
  void TearDown() override { force_cpu_level(std::nullopt); }
};

TEST(RowKernelTable, EachLevelHasItsTableAndEveryEntry) {
  for (int l = 0; l <= int(best_cpu_level()); ++l) {
    force_cpu_level(CpuLevel(l));
    const RowKernels& k = row_kernels();
    EXPECT_EQ(k.level, CpuLevel(l));
    const void* entries[] = {reinterpret_cast<const void*>(k.warp_point_row),
                             reinterpret_cast<const void*>(k.warp_splat_row),
                             reinterpret_cast<const void*>(k.warp_vertex_row),
                             reinterpret_cast<const void*>(k.widen_colours),
                             reinterpret_cast<const void*>(k.settle_simple_cells),
                             reinterpret_cast<const void*>(k.composite_row_decisions),
                             reinterpret_cast<const void*>(k.composite_row_colours),
                             reinterpret_cast<const void*>(k.locate_row),
                             reinterpret_cast<const void*>(k.gather_own_delta),
                             reinterpret_cast<const void*>(k.sees_row),
                             reinterpret_cast<const void*>(k.accumulate),
                             reinterpret_cast<const void*>(k.resolve_row),
                             reinterpret_cast<const void*>(k.map_colours)};
    for (const void* e : entries) EXPECT_NE(e, nullptr) << cpu_level_name(CpuLevel(l));
    // A higher level runs its own copy of each loop, not the baseline's.
    if (l > 0) {
      const auto own = k.warp_vertex_row;
      force_cpu_level(CpuLevel::kBaseline);
      EXPECT_NE(own, row_kernels().warp_vertex_row) << cpu_level_name(CpuLevel(l));
    }
  }
  force_cpu_level(std::nullopt);
}

TEST_P(RowKernelLevels, WarpRowsGiveTheBaselineBits) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const WarpPlan plan = random_plan(rng);
    const int y = int(rng() % 120);
    const std::vector<float> delta = random_delta(rng, trial % 3 == 0 ? 1e-3f : 0.3f);
    const int W = 150 + int(rng() % 100), H = 80 + int(rng() % 80);
    struct Out {
      std::vector<std::int32_t> pixel = std::vector<std::int32_t>(kN),
                                first = std::vector<std::int32_t>(kN),
                                columns = std::vector<std::int32_t>(kN),
                                rows = std::vector<std::int32_t>(kN),
                                targets = std::vector<std::int32_t>(kN);
      std::vector<std::vector<float>> f =
          std::vector<std::vector<float>>(13, std::vector<float>(kN));
    };
    const auto run = [&](const RowKernels& k) {
      Out o;
      k.warp_point_row(plan, y, delta.data(), kN, W, H, o.pixel.data(), o.f[0].data());
      k.warp_splat_row(plan, y, 2.5f, delta.data(), kN, W, H, o.first.data(), o.columns.data(),
                       o.rows.data(), o.f[1].data());
      k.warp_vertex_row(plan, y, delta.data(), kN, W, H, o.f[2].data(), o.f[3].data(),
                        o.f[4].data(), o.f[5].data(), o.f[6].data(), o.f[7].data(), o.f[8].data(),
                        o.f[9].data(), o.f[10].data(), o.f[11].data(), o.f[12].data(),
                        o.targets.data());
      return o;
    };
    const Out base = run(at(CpuLevel::kBaseline)), got = run(at(GetParam()));
    ASSERT_TRUE(same_bits(base.pixel, got.pixel)) << "warp_point_row, trial " << trial;
    ASSERT_TRUE(same_bits(base.first, got.first) && same_bits(base.columns, got.columns) &&
                same_bits(base.rows, got.rows))
        << "warp_splat_row, trial " << trial;
    ASSERT_TRUE(same_bits(base.targets, got.targets)) << "warp_vertex_row, trial " << trial;
    for (std::size_t i = 0; i < base.f.size(); ++i)
      ASSERT_TRUE(same_bits(base.f[i], got.f[i])) << "float output " << i << ", trial " << trial;
  }
}

TEST_P(RowKernelLevels, CellsColoursAndCompositingGiveTheBaselineBits) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  long settled = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const WarpPlan plan = random_plan(rng);
    const int W = 150 + int(rng() % 100), H = 80 + int(rng() % 80);
    // Two vertex rows from the baseline, then the cells between them.
    std::vector<std::vector<float>> rows[2];
    std::vector<float> deltas[2];
    std::vector<std::uint8_t> rgb(3 * kN);
    for (std::uint8_t& c : rgb) c = std::uint8_t(byte(rng));
    std::vector<std::int32_t> targets(kN);
    for (int r = 0; r < 2; ++r) {
      deltas[r] = random_delta(rng, 0.3f, trial % 2 ? 0.01f : 0.3f);  // smooth: cells settle
      rows[r].assign(15, std::vector<float>(kN));
      auto& f = rows[r];
      at(CpuLevel::kBaseline)
          .warp_vertex_row(plan, r, deltas[r].data(), kN, W, H, f[0].data(), f[1].data(),
                           f[2].data(), f[3].data(), f[4].data(), f[5].data(), f[6].data(),
                           f[7].data(), f[8].data(), f[9].data(), f[10].data(), targets.data());
      at(CpuLevel::kBaseline)
          .widen_colours(rgb.data(), kN, f[11].data(), f[12].data(), f[13].data());
    }
    const auto arrays = [&](int r) {
      auto& f = rows[r];
      return VertexArrays{f[3].data(),  f[4].data(),  deltas[r].data(), f[5].data(),
                          f[6].data(),  f[7].data(),  f[8].data(),      f[9].data(),
                          f[10].data(), f[11].data(), f[12].data(),     f[13].data()};
    };
    const CellLimits limits{W, H, 64.0f, 0.1f};
    const auto cells = [&](const RowKernels& k) {
      std::vector<std::int32_t> pixel(kN), second(kN);
      std::vector<std::vector<float>> f(8, std::vector<float>(kN));
      const CellResults out{pixel.data(),  f[0].data(), f[1].data(), f[2].data(), f[3].data(),
                            second.data(), f[4].data(), f[5].data(), f[6].data(), f[7].data()};
      k.settle_simple_cells(arrays(0), arrays(1), kN - 1, limits, out);
      std::vector<float> colours(3 * kN);
      k.widen_colours(rgb.data(), kN, colours.data(), colours.data() + kN, colours.data() + 2 * kN);
      // A settled cell's colours matter only where it paints: compare those.
      for (int i = 0; i < kN - 1; ++i) {
        if (pixel[i] < 0) f[0][i] = f[1][i] = f[2][i] = f[3][i] = 0;
        if (second[i] < 0) f[4][i] = f[5][i] = f[6][i] = f[7][i] = 0;
      }
      return std::make_tuple(pixel, second, f, colours);
    };
    const auto base_cells = cells(at(CpuLevel::kBaseline));
    ASSERT_TRUE(base_cells == cells(at(GetParam())))
        << "settle_simple_cells or widen_colours, trial " << trial;
    for (const std::int32_t p : std::get<0>(base_cells)) settled += p >= 0;

    // Compositing one row onto another.
    std::vector<std::uint8_t> next_holes(kN), holes(kN), next_colour(3 * kN), colour(3 * kN);
    std::vector<float> next_delta = random_delta(rng, 0.3f), delta = random_delta(rng, 0.3f),
                       weight(kN);
    for (int x = 0; x < kN; ++x) {
      next_holes[x] = rng() % 5 == 0, holes[x] = rng() % 5 == 0;
      weight[x] = float(rng() % 4) * 0.5f;
      if (rng() % 3 == 0) next_delta[x] = delta[x] * 1.01f;  // one surface: blended
    }
    for (std::uint8_t& c : next_colour) c = std::uint8_t(byte(rng));
    for (std::uint8_t& c : colour) c = std::uint8_t(byte(rng));
    const auto composite_row = [&](const RowKernels& k) {
      auto h = holes;
      auto d = delta;
      auto w = weight;
      auto c = colour;
      std::vector<float> factor(3 * kN);
      k.composite_row_decisions(kN, 1.02f, 0.7f, next_holes.data(), next_delta.data(), h.data(),
                                d.data(), w.data(), factor.data());
      k.composite_row_colours(3 * kN, factor.data(), next_colour.data(), c.data());
      return std::make_tuple(
          h, c, w,
          std::vector<std::uint32_t>(reinterpret_cast<const std::uint32_t*>(d.data()),
                                     reinterpret_cast<const std::uint32_t*>(d.data()) + kN));
    };
    ASSERT_TRUE(composite_row(at(CpuLevel::kBaseline)) == composite_row(at(GetParam())))
        << "composite rows, trial " << trial;
  }
  EXPECT_GT(settled, 1000) << "the rows should have cells the stage settles";
}

TEST_P(RowKernelLevels, FetchRowsGiveTheBaselineBits) {
  std::mt19937 rng(13);
  std::uniform_int_distribution<int> byte(0, 255);
  long seen_pixels = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto [source, desired] = random_views(rng);
    const WarpPlan to_source = WarpPlan::create(desired, source);
    const WarpPlan from_source = WarpPlan::create(source, desired);
    const int TW = 150 + int(rng() % 100), TH = 80 + int(rng() % 80);
    Image texture(TW, TH, 3);
    for (std::size_t i = 0; i < texture.size(); ++i) texture.data()[i] = std::uint8_t(byte(rng));
    std::vector<float> source_delta;
    while (source_delta.size() < std::size_t(TW) * TH) {
      const std::vector<float> row = random_delta(rng, 0.3f);
      source_delta.insert(source_delta.end(), row.begin(), row.end());
    }
    const std::vector<float> delta_prime = random_delta(rng, 0.3f);
    std::vector<std::uint8_t> holes(kN);
    for (std::uint8_t& h : holes) h = rng() % 6 == 0;
    const int y = int(rng() % 120);
    const bool bicubic = trial % 2 == 0;
    const auto run = [&](const RowKernels& k) {
      std::vector<float> u(kN), v(kN), own(kN), sums(4 * kN, 0.0f);
      std::vector<std::int32_t> at_sample(kN), seen(kN);
      k.locate_row(RowWarp(to_source, y), delta_prime.data(), holes.data(), kN, TW, TH, u.data(),
                   v.data(), at_sample.data());
      k.gather_own_delta(source_delta.data(), at_sample.data(), kN, own.data());
      k.sees_row(BackWarp(from_source), u.data(), v.data(), at_sample.data(), own.data(), kN, y,
                 4.0f, seen.data());
      const std::vector<std::int32_t> seen_before = seen;
      const RowSums row_sums{sums.data(), sums.data() + kN, sums.data() + 2 * kN,
                             sums.data() + 3 * kN};
      k.accumulate(texture, bicubic, seen.data(), u.data(), v.data(), 0.6f, kN, row_sums);
      std::vector<std::uint32_t> bits(sums.size());
      std::memcpy(bits.data(), sums.data(), sums.size() * sizeof(float));
      std::vector<std::uint32_t> own_bits(kN);
      std::memcpy(own_bits.data(), own.data(), kN * sizeof(float));
      // The colours from those sums, over a row that already has some (kept where unseen).
      std::vector<std::uint8_t> colours(3 * kN);
      for (std::size_t i = 0; i < colours.size(); ++i) colours[i] = std::uint8_t(i * 7);
      k.resolve_row(row_sums.r, row_sums.g, row_sums.b, row_sums.total, kN, colours.data());
      return std::make_tuple(at_sample, own_bits, seen_before, bits, colours);
    };
    const auto base = run(at(CpuLevel::kBaseline));
    ASSERT_TRUE(base == run(at(GetParam()))) << "fetch rows, trial " << trial;
    for (const std::int32_t s : std::get<2>(base)) seen_pixels += s;
  }
  EXPECT_GT(seen_pixels, 1000) << "the rows should exercise the texture reads";
}

// Smooth rows, whose taps lie close together in the texture: where the CPU has AVX-512 VBMI,
// x86-64-v4 reads those from windows of the texture instead of gathering them (fetch_window.h).
TEST_P(RowKernelLevels, TexturesReadFromWindowsGiveTheBaselineBits) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<float> unit(0, 1);
  long windowed = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int TW = 60 + int(rng() % 200), TH = 8 + int(rng() % 40);
    Image texture(TW, TH, 3);
    for (std::size_t i = 0; i < texture.size(); ++i) texture.data()[i] = std::uint8_t(rng());
    // A row that runs across the texture at a slope (rows change within groups), reaching its
    // borders and its last row, with a jump now and then.
    std::vector<float> u(kN), v(kN);
    const float step = 0.5f + unit(rng), slope = 0.2f * (unit(rng) - 0.5f);
    const float u0 = -3 + 6 * unit(rng), v0 = float(TH - 1) * unit(rng);
    for (int x = 0; x < kN; ++x) {
      u[x] = std::fmod(u0 + step * float(x) + 0.3f * unit(rng), float(TW + 4)) - 2;
      v[x] = std::clamp(v0 + slope * float(x) + 0.2f * unit(rng), -0.49f, float(TH) - 0.51f);
      if (rng() % 40 == 0) u[x] = float(TW - 1) * unit(rng);
    }
    std::vector<std::int32_t> seen(kN);
    for (std::int32_t& s : seen) s = rng() % 10 != 0;
    const bool bicubic = trial % 2 == 0;
    const auto run = [&](const RowKernels& k) {
      std::vector<float> sums(4 * kN, 0.0f);
      std::vector<std::int32_t> left = seen;
      k.accumulate(texture, bicubic, left.data(), u.data(), v.data(), 0.6f, kN,
                   {sums.data(), sums.data() + kN, sums.data() + 2 * kN, sums.data() + 3 * kN});
      std::vector<std::uint32_t> bits(sums.size());
      std::memcpy(bits.data(), sums.data(), sums.size() * sizeof(float));
      return bits;
    };
    ASSERT_EQ(run(at(CpuLevel::kBaseline)), run(at(GetParam()))) << "trial " << trial;
    // The source's δ at the samples nearest those positions, the plane's last among them.
    std::vector<float> delta(std::size_t(TW) * TH);
    for (float& d : delta) d = unit(rng) < 0.1f ? kUnknownDelta : unit(rng);
    std::vector<std::int32_t> nearest(kN);
    for (int x = 0; x < kN; ++x) {
      const int iu = std::clamp(int(std::lround(u[x])), 0, TW - 1);
      const int iv = std::clamp(int(std::lround(v[x])), 0, TH - 1);
      nearest[x] = seen[x] ? iv * TW + iu : -1;
    }
    nearest[kN - 1] = TW * TH - 1;  // the plane's last sample
    const auto own = [&](const RowKernels& k) {
      std::vector<float> values(kN);
      k.gather_own_delta(delta.data(), nearest.data(), kN, values.data());
      std::vector<std::uint32_t> bits(kN);
      std::memcpy(bits.data(), values.data(), kN * sizeof(float));
      return bits;
    };
    ASSERT_EQ(own(at(CpuLevel::kBaseline)), own(at(GetParam()))) << "own δ, trial " << trial;
    if (fetch_window_available()) {
      std::vector<float> sums(4 * kN, 0.0f);
      std::vector<std::int32_t> left = seen;
      accumulate_windowed(
          texture, bicubic, left.data(), u.data(), v.data(), 0.6f, kN,
          {sums.data(), sums.data() + kN, sums.data() + 2 * kN, sums.data() + 3 * kN});
      for (int x = 0; x < kN; ++x) windowed += seen[x] && !left[x];
    }
  }
  if (fetch_window_available()) {
    EXPECT_GT(windowed, 5000) << "most of the smooth rows' pixels should be read from windows";
  }
}

TEST_P(RowKernelLevels, ColourTablesGiveTheBaselineBits) {
  std::mt19937 rng(17);
  // Sizes around the 64-pixel blocks of the vector copy, so that its tail runs too.
  for (const std::size_t pixels : {0u, 1u, 2u, 63u, 64u, 65u, 127u, 128u, 129u, 1000u, 4099u}) {
    ChannelTables tables;
    for (auto& t : tables)
      for (std::uint8_t& e : t) e = std::uint8_t(rng());
    std::vector<std::uint8_t> rgb(3 * pixels);
    for (std::uint8_t& c : rgb) c = std::uint8_t(rng());
    // Every byte value in every channel, where the image is large enough.
    for (std::size_t i = 0; i < rgb.size() && i < 3 * 256; ++i) rgb[i] = std::uint8_t(i / 3);
    std::vector<std::uint8_t> expected = rgb;
    for (std::size_t i = 0; i < expected.size(); ++i) expected[i] = tables[i % 3][expected[i]];
    for (const CpuLevel level : {CpuLevel::kBaseline, GetParam()}) {
      std::vector<std::uint8_t> mapped = rgb;
      at(level).map_colours(tables, mapped.data(), pixels);
      EXPECT_EQ(mapped, expected) << cpu_level_name(level) << ", " << pixels << " pixels";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryLevelOfThisCpu, RowKernelLevels,
                         ::testing::ValuesIn(test::levels_of_this_cpu(CpuLevel::kX86_64_v3)),
                         test::level_test_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RowKernelLevels);

}  // namespace
}  // namespace stereocast::detail::fast
