// The fast warp kernels against their plain twins (the definition), in the manner of
// dav1d's checkasm: random references and desired views biased to the edges — unknown,
// negative, infinite, zero and huge δ, depth discontinuities, epipoles inside, on and
// outside the image and at infinity, points behind the desired view, magnifying and
// shrinking views, 1- and 2-pixel images. Points must be bit-identical: colour, δ' (NaN where
// nothing landed) and holes; Jacobian splats and facets, computed in single precision by the
// fast kernels, within the tolerance expect_within() states. The vectorised composite()
// against its plain definition likewise, and the backward colour fetch (single precision)
// against its plain twin within a level of rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>

#include "../support/cpu_levels.h"
#include "../support/synthetic_pair.h"
#include "composite_plain.h"
#include "stereocast/composite.h"
#include "stereocast/receiver.h"
#include "stereocast/synth.h"
#include "warp_kernels.h"
#include "warp_rows_fast.h"

namespace stereocast {
namespace {

using detail::fast_warp_kernels;
using detail::plain_warp_kernels;
using detail::fast::CpuLevel;

// Every test of the fast kernels runs once per CPU level this machine can run (the row
// kernels' copies for x86-64, x86-64-v3 and x86-64-v4, row_kernels.h), each against the
// plain kernels: a level the CI machine would not pick is tested too.
using test::levels_of_this_cpu;

class FastKernels : public ::testing::TestWithParam<CpuLevel> {
 protected:
  void SetUp() override { detail::fast::force_cpu_level(GetParam()); }
  void TearDown() override { detail::fast::force_cpu_level(std::nullopt); }
};

// A δ map of a few planes at different distances, with a sprinkling of the edge values.
DeltaMap random_delta(std::mt19937& rng, int w, int h) {
  std::uniform_real_distribution<float> unit(0, 1);
  const float edge_values[] = {kUnknownDelta, -1.0f, 0.0f, INFINITY, 1e30f, 1e-30f};
  const float levels[] = {0.05f, 0.1f, 0.3f, 1.0f};
  const int split_x = int(unit(rng) * float(w)), split_y = int(unit(rng) * float(h));
  const float slope = 0.02f * (unit(rng) - 0.5f);
  DeltaMap d(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int region = (x < split_x) + 2 * (y < split_y);
      float value = levels[region] * (1 + slope * float(x - y));
      if (unit(rng) < 0.03f) value = edge_values[rng() % 6];
      d.at(x, y) = value;
    }
  return d;
}

Image random_colour(std::mt19937& rng, int w, int h) {
  Image c(w, h, 3);
  for (std::size_t i = 0; i < c.size(); ++i) c.data()[i] = std::uint8_t(rng());
  return c;
}

// A desired view near, far from, behind or turned away from the reference.
View random_desired(std::mt19937& rng, const View& ref) {
  std::uniform_real_distribution<double> unit(-1, 1);
  const double scales[] = {0.01, 0.3, 3.0, 30.0};
  const double s = scales[rng() % 4];
  Vec3 C = ref.C() + Vec3{unit(rng), unit(rng), unit(rng)} * s;
  if (rng() % 8 == 0) C = ref.C();  // rotation or zoom only: epipole (0, 0, 0)
  const double yaw = rng() % 6 == 0 ? 2.0 * unit(rng) : 0.1 * unit(rng);
  const double c = std::cos(yaw), sn = std::sin(yaw);
  const Mat3 R = Mat3::from_rows({c, 0, -sn}, {0, 1, 0}, {sn, 0, c});
  const int w = std::max(1, ref.width() + int(rng() % 7) - 3);
  const int h = std::max(1, ref.height() + int(rng() % 7) - 3);
  const double zooms[] = {1.0, 0.4, 2.5};
  const double f = ref.width() * zooms[rng() % 3];
  const Mat3 K = Mat3::from_rows({f, 0, (w - 1) / 2.0}, {0, f, (h - 1) / 2.0}, {0, 0, 1});
  return View::from_krc(K, R, C, w, h).value();
}

bool same_floats(const DeltaMap& a, const DeltaMap& b) {
  return a.same_size(b) && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// How far a single-precision kernel's output is from the plain one's.
struct Difference {
  std::size_t pixels = 0;     // of the desired image
  std::size_t coverage = 0;   // covered in one and a hole in the other
  std::size_t colour = 0;     // covered in both, another colour
  double delta_relative = 0;  // largest |δ'fast − δ'plain| / δ'plain where colours agree
};

Difference difference(const WarpedImage& fast, const WarpedImage& plain) {
  Difference d;
  d.pixels = fast.holes.size();
  for (int y = 0; y < fast.holes.height(); ++y)
    for (int x = 0; x < fast.holes.width(); ++x) {
      if (fast.holes.at(x, y) != plain.holes.at(x, y)) {
        ++d.coverage;
        continue;
      }
      if (fast.holes.at(x, y)) continue;
      bool same = true;
      for (int c = 0; c < 3; ++c) same &= fast.colour.at(x, y, c) == plain.colour.at(x, y, c);
      if (!same) {
        ++d.colour;
        continue;
      }
      const double a = fast.delta.at(x, y), b = plain.delta.at(x, y);
      if (a != b) d.delta_relative = std::max(d.delta_relative, std::abs(a - b) / std::abs(b));
    }
  return d;
}

// The single-precision kernels' tolerance, as fractions of the desired pixels: where a splat's
// u ± half or a facet's edge lies within float rounding of a pixel centre, the pixel changes
// hands between neighbouring samples or triangles (colour), or, at a silhouette, between a
// surface and a hole (coverage); an interpolated colour may also round the other way.
void expect_within(const Difference& d, double coverage, double colour, double delta_relative,
                   const std::string& where) {
  ASSERT_GT(d.pixels, 0u);
  EXPECT_LE(double(d.coverage), coverage * double(d.pixels)) << where;
  EXPECT_LE(double(d.colour), colour * double(d.pixels)) << where;
  EXPECT_LE(d.delta_relative, delta_relative) << where;
}

// The differences of the single-precision kernels, summed over a test's cases.
struct Differences {
  Difference splats, facets;
  void add(Reconstruction method, const Difference& d) {
    Difference& sum = method == Reconstruction::kSplats ? splats : facets;
    sum.pixels += d.pixels;
    sum.coverage += d.coverage;
    sum.colour += d.colour;
    sum.delta_relative = std::max(sum.delta_relative, d.delta_relative);
  }
};

// Points: bit-identical. Splats and facets: their difference is added to `differences`.
void compare_with_plain(const Reference& ref, const View& desired, const WarpOptions& options,
                        const std::string& where, Differences& differences) {
  WarpedImage plain, fast;
  detail::warp_with(plain_warp_kernels(), ref, desired, options, plain);
  detail::warp_with(fast_warp_kernels(), ref, desired, options, fast);
  if (options.reconstruction != Reconstruction::kPoints) {
    differences.add(options.reconstruction, difference(fast, plain));
    return;
  }
  EXPECT_EQ(fast.colour, plain.colour) << where;
  EXPECT_TRUE(same_floats(fast.delta, plain.delta)) << where;
  EXPECT_EQ(fast.holes, plain.holes) << where;
}

constexpr Reconstruction kMethods[] = {Reconstruction::kPoints, Reconstruction::kSplats,
                                       Reconstruction::kFacets};

TEST_P(FastKernels, RandomReferencesAndViewsMatchPlain) {
  Differences differences;
  std::mt19937 rng(6);
  const std::array<int, 2> sizes[] = {{1, 1}, {1, 7}, {7, 1}, {2, 2}, {3, 5}, {17, 9}, {64, 48}};
  for (int trial = 0; trial < 300; ++trial) {
    const auto [w, h] = sizes[trial % 7];
    const View view = View::pinhole(w, h, std::max(w, 4), {0, 0, 0}).value();
    const Reference ref =
        Reference::create(view, random_colour(rng, w, h), random_delta(rng, w, h)).value();
    const View desired = random_desired(rng, view);
    WarpOptions options;
    options.max_splat_px = trial % 5 == 0 ? 1e9 : 8;
    options.max_facet_extent_px = trial % 7 == 0 ? 1e9 : 64;
    for (Reconstruction method : kMethods) {
      options.reconstruction = method;
      compare_with_plain(
          ref, desired, options,
          "trial " + std::to_string(trial) + " method " + std::to_string(int(method)), differences);
    }
  }
  // Measured: 3 coverage and 16 colour differences in 136 151 pixels, δ' within 2.8e-4
  // (views far from or behind the reference magnify float rounding).
  expect_within(differences.splats, 0.001, 0.005, 1e-3, "random views, splats");
  // Measured: 4 coverage and 31 colour differences, δ' within 3.9e-4.
  expect_within(differences.facets, 0.001, 0.005, 1e-3, "random views, facets");
}

TEST_P(FastKernels, SyntheticScenesMatchPlain) {
  Differences differences;
  for (const std::string& name : synth::scene_names()) {
    const synth::Scene scene = synth::make_scene(name).value();
    const synth::Rig rig = synth::default_rig(scene, 240, 180);
    synth::Rendering r = synth::render(scene, rig.left);
    const Reference ref =
        Reference::create(rig.left, std::move(r.colour), std::move(r.delta)).value();
    for (const Vec3& C : {Vec3{0.3, 0.05, 0.1}, Vec3{-0.2, 0.1, -0.5}, Vec3{0.1, -0.1, 0.8}}) {
      const View desired = View::pinhole(240, 180, 240, C).value();
      for (Reconstruction method : kMethods) {
        WarpOptions options;
        options.reconstruction = method;
        compare_with_plain(ref, desired, options, name + " method " + std::to_string(int(method)),
                           differences);
      }
    }
  }
  // Measured: 6 coverage and 976 colour differences in 388 800 pixels, δ' within 1.5e-7.
  expect_within(differences.splats, 0.0001, 0.005, 1e-6, "synthetic scenes, splats");
  // Measured: 17 coverage and 1206 colour differences (interpolated colours may round the
  // other way), δ' within 3.2e-5.
  expect_within(differences.facets, 0.0001, 0.005, 1e-4, "synthetic scenes, facets");
}

// The backward fetch's differences from its plain twin: the surfaces come from the forward
// warps (facets, composited, holes filled), and each fetch reads back into its own copy. Adds
// how many pixels differ by more than one level in some channel (where a source's visibility
// test or nearest sample flips under float rounding) and how many by exactly one (the blend
// rounding the other way).
struct FetchDifference {
  std::size_t pixels = 0, by_one = 0, beyond_one = 0;
};

void add_fetch_difference(const std::array<const Reference*, 2>& refs, const View& desired,
                          detail::FetchFilter filter, FetchDifference& d) {
  SynthesisOptions forward;
  forward.fetch = ColourFetch::kForwardWarp;
  WarpedImage surfaces;
  SynthesisScratch scratch;
  synthesize_view(refs, desired, forward, surfaces, scratch);
  const std::array<detail::FetchSource, 2> sources{detail::FetchSource{refs[0], 2.0},
                                                   detail::FetchSource{refs[1], 1.0}};
  WarpedImage plain = surfaces, fast = surfaces;
  plain_warp_kernels().fetch_backward(sources, desired, 2.0, filter, plain);
  fast_warp_kernels().fetch_backward(sources, desired, 2.0, filter, fast);
  EXPECT_EQ(fast.holes, plain.holes);
  EXPECT_TRUE(same_floats(fast.delta, plain.delta));
  d.pixels += plain.holes.size();
  for (int y = 0; y < desired.height(); ++y)
    for (int x = 0; x < desired.width(); ++x) {
      int largest = 0;
      for (int c = 0; c < 3; ++c)
        largest = std::max(largest,
                           std::abs(int(fast.colour.at(x, y, c)) - int(plain.colour.at(x, y, c))));
      d.by_one += largest == 1;
      d.beyond_one += largest > 1;
    }
}

// Both filters' differences added to `d`.
void add_fetch_differences(const std::array<const Reference*, 2>& refs, const View& desired,
                           FetchDifference& d) {
  for (auto filter : {detail::FetchFilter::kBicubic, detail::FetchFilter::kBilinear})
    add_fetch_difference(refs, desired, filter, d);
}

TEST_P(FastKernels, FetchBackwardMatchesPlain) {
  FetchDifference total;
  for (const std::string& name : synth::scene_names()) {
    const testing::SyntheticPair pair = testing::synthetic_pair(name, 240, 180);
    const std::array<const Reference*, 2> refs{&pair.left, &pair.right};
    for (const Vec3& C : {Vec3{0.5, 0.02, 0.05}, Vec3{-0.4, 0.1, -0.3}, Vec3{1.6, -0.1, 0.4}})
      add_fetch_differences(refs, View::pinhole(240, 180, 260, C).value(), total);
  }
  ASSERT_GT(total.pixels, 0u);
  // Measured (both filters): 148 of 777 600 pixels one level apart, none more.
  EXPECT_LE(double(total.by_one), 0.002 * double(total.pixels));
  EXPECT_LE(double(total.beyond_one), 0.0005 * double(total.pixels));
}

// Random references (edge values of δ, colours of full contrast) seen from random views:
// nothing but rounding may differ, and no sample is read outside a texture (ASan).
TEST_P(FastKernels, FetchBackwardOnRandomReferences) {
  std::mt19937 rng(5);
  FetchDifference total;
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 1 + int(rng() % 40), h = 1 + int(rng() % 30);
    std::vector<Reference> refs;
    for (int k = 0; k < 2; ++k) {
      const View view = View::pinhole(w, h, w, {0.1 * k, 0, 0}).value();
      refs.push_back(
          Reference::create(view, random_colour(rng, w, h), random_delta(rng, w, h)).value());
    }
    const View desired = random_desired(rng, refs[0].view());
    add_fetch_differences({&refs[0], &refs[1]}, desired, total);
  }
  ASSERT_GT(total.pixels, 0u);
  // Measured (both filters): 2 of 28 414 pixels one level apart, none more.
  EXPECT_LE(double(total.by_one), 0.002 * double(total.pixels));
  EXPECT_LE(double(total.beyond_one), 0.001 * double(total.pixels));
}

// A warped image of random colours with holes, and δ' at a few levels with small offsets, so
// that both sides of every same-surface test occur.
WarpedImage random_warped(std::mt19937& rng, int w, int h) {
  std::uniform_real_distribution<float> unit(0, 1);
  WarpedImage image;
  image.reset(w, h);
  image.colour = random_colour(rng, w, h);
  const float levels[] = {0.1f, 0.3f, 1.0f};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (unit(rng) < 0.2f) continue;  // a hole: δ' stays unknown
      image.holes.at(x, y) = 0;
      image.delta.at(x, y) = levels[rng() % 3] * (1 + 0.04f * (unit(rng) - 0.5f));
    }
  return image;
}

TEST_P(FastKernels, CompositeBitIdenticalToPlain) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 1 + int(rng() % 97), h = 1 + int(rng() % 13);
    WarpedImage fast = random_warped(rng, w, h);
    Plane<float> fast_weight(w, h, 1, 0.7f);
    WarpedImage plain = fast;
    Plane<float> plain_weight = fast_weight;
    for (int layer = 0; layer < 3; ++layer) {
      const WarpedImage next = random_warped(rng, w, h);
      const float next_weight = 0.2f + float(rng() % 100) / 50.0f;
      composite(fast, fast_weight, next, next_weight, 0.02);
      detail::composite_plain(plain, plain_weight, next, next_weight, 0.02);
    }
    const std::string where = "trial " + std::to_string(trial);
    EXPECT_EQ(fast.colour, plain.colour) << where;
    EXPECT_TRUE(same_floats(fast.delta, plain.delta)) << where;
    EXPECT_EQ(fast.holes, plain.holes) << where;
    EXPECT_TRUE(std::memcmp(fast_weight.data(), plain_weight.data(),
                            fast_weight.size() * sizeof(float)) == 0)
        << where;
  }
}

TEST_P(FastKernels, CompositeUniformWeightIsTheFilledPlane) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 1 + int(rng() % 97), h = 1 + int(rng() % 13);
    WarpedImage uniform = random_warped(rng, w, h);
    WarpedImage plane = uniform;
    Plane<float> weight(w, h, 1, 0.7f);
    const WarpedImage next = random_warped(rng, w, h);
    composite(uniform, 0.7f, next, 1.3f, 0.02);
    detail::composite_plain(plane, weight, next, 1.3f, 0.02);
    EXPECT_EQ(uniform.colour, plane.colour) << "trial " << trial;
    EXPECT_TRUE(same_floats(uniform.delta, plane.delta)) << "trial " << trial;
    EXPECT_EQ(uniform.holes, plane.holes) << "trial " << trial;
  }
}

// warp_into_holes() against its definition (the whole warp with the same kernels, copied
// into the holes it covers): the hole-painting point and splat kernels must give exactly
// that, since the samples painting a hole are the same, in the same order.
TEST_P(FastKernels, IntoHolesIsTheWholeWarpCopiedIntoTheHoles) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 60; ++trial) {
    const int w = 17 + int(rng() % 40), h = 9 + int(rng() % 30);
    const View view = View::pinhole(w, h, w, {0, 0, 0}).value();
    const Reference ref =
        Reference::create(view, random_colour(rng, w, h), random_delta(rng, w, h)).value();
    const View desired = random_desired(rng, view);
    const WarpedImage base = random_warped(rng, desired.width(), desired.height());
    for (Reconstruction method : kMethods) {
      WarpOptions options;
      options.reconstruction = method;
      for (const detail::WarpKernels* kernels : {&plain_warp_kernels(), &fast_warp_kernels()}) {
        WarpedImage whole, expected = base, painted = base;
        detail::warp_with(*kernels, ref, desired, options, whole);
        for (std::size_t i = 0; i < whole.holes.size(); ++i) {
          if (!expected.holes.data()[i] || whole.holes.data()[i]) continue;
          std::memcpy(expected.colour.data() + 3 * i, whole.colour.data() + 3 * i, 3);
          expected.delta.data()[i] = whole.delta.data()[i];
          expected.holes.data()[i] = 0;
        }
        detail::warp_into_holes_with(*kernels, ref, desired, options, painted);
        const std::string where = std::string(kernels->name) + " trial " + std::to_string(trial) +
                                  " method " + std::to_string(int(method));
        EXPECT_EQ(painted.colour, expected.colour) << where;
        EXPECT_TRUE(same_floats(painted.delta, expected.delta)) << where;
        EXPECT_EQ(painted.holes, expected.holes) << where;
      }
    }
  }
}

TEST_P(FastKernels, ReceiverOutputDoesNotDependOnTheThreadCount) {
  const testing::SyntheticPair pair = testing::synthetic_pair("occluders", 160, 120);
  const std::array<const Reference*, 2> refs{&pair.left, &pair.right};
  std::vector<View> eyes;
  for (int viewer = 0; viewer < 3; ++viewer)
    for (double x : {0.1, 0.9})
      eyes.push_back(View::pinhole(160, 120, 160, {x, 0.05 * viewer, 0.1}).value());
  std::vector<WarpedImage> expected(eyes.size());
  Receiver one(1);
  one.set_references(refs);
  one.render(eyes, expected);
  for (int threads : {2, 3}) {
    Receiver many(threads);
    many.set_references(refs);
    std::vector<WarpedImage> out(eyes.size());
    for (int frame = 0; frame < 2; ++frame) {
      many.render(eyes, out);
      for (std::size_t i = 0; i < eyes.size(); ++i) {
        EXPECT_EQ(out[i].colour, expected[i].colour) << threads << " threads, view " << i;
        EXPECT_TRUE(same_floats(out[i].delta, expected[i].delta)) << threads << " threads";
        EXPECT_EQ(out[i].holes, expected[i].holes) << threads << " threads, view " << i;
      }
    }
  }
}

// The levels differ in instructions only: on the synthetic scenes every level's warp is the
// baseline level's, bit for bit, for every reconstruction.
TEST(FastKernelLevels, EveryLevelGivesTheBaselinesImages) {
  const testing::SyntheticPair pair = testing::synthetic_pair("boxes", 200, 150);
  const View desired = View::pinhole(200, 150, 200, {0.4, 0.05, 0.2}).value();
  for (Reconstruction method : kMethods) {
    WarpOptions options;
    options.reconstruction = method;
    detail::fast::force_cpu_level(CpuLevel::kBaseline);
    WarpedImage baseline;
    detail::warp_with(fast_warp_kernels(), pair.left, desired, options, baseline);
    for (CpuLevel level : levels_of_this_cpu()) {
      detail::fast::force_cpu_level(level);
      WarpedImage out;
      detail::warp_with(fast_warp_kernels(), pair.left, desired, options, out);
      const std::string where = std::string(detail::fast::cpu_level_name(level)) + " method " +
                                std::to_string(int(method));
      EXPECT_EQ(out.colour, baseline.colour) << where;
      EXPECT_TRUE(same_floats(out.delta, baseline.delta)) << where;
      EXPECT_EQ(out.holes, baseline.holes) << where;
    }
  }
  // The backward fetch likewise, onto the facets' surfaces.
  WarpedImage surfaces;
  detail::warp_with(fast_warp_kernels(), pair.left, desired, WarpOptions{}, surfaces);
  const std::array<detail::FetchSource, 2> sources{detail::FetchSource{&pair.left, 1.0},
                                                   detail::FetchSource{&pair.right, 0.5}};
  for (auto filter : {detail::FetchFilter::kBicubic, detail::FetchFilter::kBilinear}) {
    WarpedImage baseline = surfaces;
    detail::fast::force_cpu_level(CpuLevel::kBaseline);
    fast_warp_kernels().fetch_backward(sources, desired, 2.0, filter, baseline);
    for (CpuLevel level : levels_of_this_cpu()) {
      detail::fast::force_cpu_level(level);
      WarpedImage out = surfaces;
      fast_warp_kernels().fetch_backward(sources, desired, 2.0, filter, out);
      EXPECT_EQ(out.colour, baseline.colour)
          << "fetch " << int(filter) << ", " << detail::fast::cpu_level_name(level);
    }
  }
  detail::fast::force_cpu_level(std::nullopt);
}

INSTANTIATE_TEST_SUITE_P(CpuLevels, FastKernels, ::testing::ValuesIn(levels_of_this_cpu()),
                         test::level_test_name);

}  // namespace
}  // namespace stereocast
