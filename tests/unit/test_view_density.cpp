// A magnified view synthesised at the references' density (decoder/src/view_density.h):
// which factor is chosen, that bringing the coarse forward part up keeps surface edges as
// steps, and that the views are as close to the truth as those synthesised at full size.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "../support/image_metrics.h"
#include "stereocast/composite.h"
#include "stereocast/synth.h"
#include "view_density.h"

namespace stereocast {
namespace {

constexpr int kWidth = 160, kHeight = 120;

// The middle of the default rig, with pixels `k` times smaller (k times the resolution).
View middle_view(const synth::Rig& rig, int k) {
  const View mid =
      View::from_p((rig.left.C() + rig.right.C()) * 0.5, rig.left.P(), kWidth, kHeight).value();
  const double c = -0.5 * (k - 1) / k;
  const Mat3 finer = Mat3::from_rows({1.0 / k, 0, c}, {0, 1.0 / k, c}, {0, 0, 1});
  return View::from_p(mid.C(), mid.P() * finer, kWidth * k, kHeight * k).value();
}

struct Pair {
  Reference left, right;
};

Pair references(const synth::Scene& scene, const synth::Rig& rig) {
  synth::Rendering l = synth::render(scene, rig.left), r = synth::render(scene, rig.right);
  return {Reference::create(rig.left, std::move(l.colour), std::move(l.delta)).value(),
          Reference::create(rig.right, std::move(r.colour), std::move(r.delta)).value()};
}

TEST(ViewDensity, TheFactorIsTheMagnificationOfTheReferencesRoundedDown) {
  const synth::Scene scene = synth::make_scene("occluders").value();
  const synth::Rig rig = synth::default_rig(scene, kWidth, kHeight);
  const Pair p = references(scene, rig);
  const Reference* refs[] = {&p.left, &p.right};
  EXPECT_EQ(detail::density_factor(refs, middle_view(rig, 1), 8), 1);
  EXPECT_EQ(detail::density_factor(refs, middle_view(rig, 3), 8), 3);
  EXPECT_EQ(detail::density_factor(refs, middle_view(rig, 5), 8), 5);
  EXPECT_EQ(detail::density_factor(refs, middle_view(rig, 5), 4), 4) << "the bound holds";
  EXPECT_EQ(detail::density_factor(refs, middle_view(rig, 5), 1), 1) << "1 turns it off";
}

TEST(ViewDensity, CoarserViewsPixelCentresAreTheCentresOfTheirBlocks) {
  const View fine = View::pinhole(10, 7, 10, {0, 0, 0}).value();
  const View coarse = detail::coarser_view(fine, 3);
  EXPECT_EQ(coarse.width(), 4);
  EXPECT_EQ(coarse.height(), 3);
  // Coarse pixel (1, 2) is the block of fine pixels 3..5 x 6..8: its centre is fine (4, 7).
  const Vec3 a = coarse.ray(1, 2), b = fine.ray(4, 7);
  EXPECT_NEAR(norm(a - b), 0, 1e-12) << "the same ray, so the same δ'";
}

TEST(ViewDensity, UpsamplingBlendsWithinASurfaceAndKeepsEdgesAsSteps) {
  // Two coarse columns of a ramp on one surface, then a nearer surface.
  WarpedImage coarse;
  coarse.reset(4, 2);
  const float deltas[] = {0.100f, 0.101f, 0.5f, 0.5f};
  const std::uint8_t grey[] = {10, 50, 200, 200};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) {
      coarse.delta.at(x, y) = deltas[x];
      for (int c = 0; c < 3; ++c) coarse.colour.at(x, y, c) = grey[x];
      coarse.holes.at(x, y) = 0;
    }
  WarpedImage out;
  detail::upsample_forward(coarse, 2, 0.02, 8, 4, out);
  // Fine x = 1 and 2 lie between coarse 0 and 1 (centres at 0.5 and 2.5): blended.
  EXPECT_EQ(out.colour.at(1, 1, 0), 20);  // 10 + (50 − 10)/4
  EXPECT_EQ(out.colour.at(2, 1, 0), 40);
  // Fine x = 3 and 4 lie between coarse 1 and 2, different surfaces: the nearest of them.
  EXPECT_EQ(out.colour.at(3, 1, 0), 50);
  EXPECT_FLOAT_EQ(out.delta.at(3, 1), 0.101f);
  EXPECT_EQ(out.colour.at(4, 1, 0), 200);
  EXPECT_FLOAT_EQ(out.delta.at(4, 1), 0.5f);
  for (int x = 0; x < 8; ++x) EXPECT_EQ(out.holes.at(x, 0), 0);
}

// Against the true view of each scene, at 3 and 5 times the references' resolution: the view
// synthesised at the references' density is within 0.3 dB of the one synthesised at full
// size, for the default synthesis and the real-time one.
TEST(ViewDensity, MagnifiedViewsAreAsTrueAsAtFullSize) {
  for (const std::string& name : synth::scene_names()) {
    const synth::Scene scene = synth::make_scene(name).value();
    const synth::Rig rig = synth::default_rig(scene, kWidth, kHeight);
    const Pair p = references(scene, rig);
    const Reference* refs[] = {&p.left, &p.right};
    for (const int k : {3, 5}) {
      const View desired = middle_view(rig, k);
      const Image truth = synth::render(scene, desired).colour;
      const Mask all(desired.width(), desired.height(), 1, 1),
          none(all.width(), all.height(), 1, 0);
      for (const bool real_time : {false, true}) {
        SynthesisOptions options = real_time ? real_time_synthesis() : SynthesisOptions{};
        SynthesisScratch scratch;
        WarpedImage coarse, full;
        synthesize_view(refs, desired, options, coarse, scratch);
        options.max_density_factor = 1;
        synthesize_view(refs, desired, options, full, scratch);
        const double at_density = testing::masked_psnr(coarse.colour, truth, all, none).psnr_db;
        const double at_full = testing::masked_psnr(full.colour, truth, all, none).psnr_db;
        std::printf("%s, %dx, %s: at the references' density %.2f dB, at full size %.2f dB\n",
                    name.c_str(), k, real_time ? "real-time" : "default", at_density, at_full);
        EXPECT_GT(at_density, at_full - 0.3) << name << " " << k << "x";
      }
    }
  }
}

}  // namespace
}  // namespace stereocast
