#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "../support/image_metrics.h"
#include "../support/synthetic_pair.h"
#include "stereocast/composite.h"
#include "stereocast/exposure.h"
#include "stereocast/synth.h"

namespace stereocast {
namespace {

TEST(Composite, TheSecondReferenceFillsWhatTheFirstCouldNotSee) {
  const testing::SyntheticPair pair = testing::synthetic_pair("occluders", 320, 240);
  const synth::Scene& scene = pair.scene;
  const synth::Rig& rig = pair.rig;
  const Reference &left = pair.left, &right = pair.right;
  const View middle = View::pinhole(320, 240, 320, (rig.left.C() + rig.right.C()) * 0.5).value();
  const synth::Rendering truth = synth::render(scene, middle);

  WarpedImage eye = warp(left, middle);
  const double single = eye.hole_fraction();
  Plane<float> weight(320, 240, 1, 1.0f);
  composite(eye, weight, warp(right, middle), 1.0f);
  const double both = eye.hole_fraction();
  EXPECT_GT(single, 0.02);
  EXPECT_LT(both, single / 4);

  const Mask everywhere(320, 240, 1, 1);
  const testing::MaskedError covered =
      testing::masked_psnr(eye.colour, truth.colour, everywhere, eye.holes);
  EXPECT_GT(covered.psnr_db, 30);
  fill_holes_from_background(eye);
  const testing::MaskedError filled =
      testing::masked_psnr(eye.colour, truth.colour, everywhere, Mask(320, 240, 1, 0));
  EXPECT_GT(filled.psnr_db, 28);
  std::printf(
      "two references: holes %.2f%% -> %.3f%%; PSNR %.2f dB covered, %.2f dB after filling\n",
      100 * single, 100 * both, covered.psnr_db, filled.psnr_db);
}

// The real-time configuration (Jacobian splats, the second reference only filling what the
// nearest could not see, with point samples) against blending, on the scenes with exact δ
// and an eye off the baseline: with exact δ and one exposure, blending has little to
// average, so filling alone must come close. Measured: blended / filled with points / filled
// with splats, boxes 34.58 / 34.39 / 34.40 dB, slanted 35.05 / 34.13 / 34.46 dB, occluders
// 31.84 / 31.81 / 31.86 dB.
TEST(Composite, FillingOnlyFromTheSecondReferenceComesCloseToBlending) {
  for (const std::string& name : synth::scene_names()) {
    const testing::SyntheticPair pair = testing::synthetic_pair(name, 320, 240);
    const synth::Scene& scene = pair.scene;
    const synth::Rig& rig = pair.rig;
    const std::array<const Reference*, 2> refs{&pair.left, &pair.right};
    const View eye =
        View::pinhole(320, 240, 320, rig.left.C() * 0.7 + rig.right.C() * 0.3 + Vec3{0, 0.04, 0.1})
            .value();
    const synth::Rendering truth = synth::render(scene, eye);
    const Mask everywhere(320, 240, 1, 1), none(320, 240, 1, 0);
    const auto psnr_of = [&](bool blend, Reconstruction filling = Reconstruction::kPoints) {
      SynthesisOptions options;
      options.fetch = ColourFetch::kForwardWarp;
      options.warp.reconstruction = Reconstruction::kSplats;
      options.blend_references = blend;
      options.filling_reconstruction = filling;
      WarpedImage out;
      SynthesisScratch scratch;
      synthesize_view(refs, eye, options, out, scratch);
      return testing::masked_psnr(out.colour, truth.colour, everywhere, none).psnr_db;
    };
    const double blended = psnr_of(true), filled = psnr_of(false);
    const double filled_by_splats = psnr_of(false, Reconstruction::kSplats);
    std::printf(
        "%s, splats, two references: blended %.2f dB; second only filling, with points "
        "%.2f dB, with splats %.2f dB\n",
        name.c_str(), blended, filled, filled_by_splats);
    EXPECT_GT(filled, 28) << name;
    EXPECT_GT(filled, blended - 1.0) << name;
    EXPECT_GT(filled, filled_by_splats - 0.5) << name;
  }
}

TEST(Composite, NearerSampleWinsSameSurfaceBlendsAndHolesFillFromTheBackgroundSide) {
  WarpedImage a, b;
  a.reset(8, 1);
  b.reset(8, 1);
  // a: background (δ' 0.1, grey 50) at x = 0..2, foreground (δ' 1, grey 200) at x = 6..7.
  for (int x : {0, 1, 2, 6, 7}) {
    const bool near = x >= 6;
    for (int c = 0; c < 3; ++c) a.colour.at(x, 0, c) = near ? 200 : 50;
    a.delta.at(x, 0) = near ? 1.0f : 0.1f;
    a.holes.at(x, 0) = 0;
  }
  // b sees something nearer at x = 1, and the same surface (within 2%) at x = 2.
  for (int x : {1, 2}) {
    for (int c = 0; c < 3; ++c) b.colour.at(x, 0, c) = 99;
    b.holes.at(x, 0) = 0;
  }
  b.delta.at(1, 0) = 0.5f;
  b.delta.at(2, 0) = 0.101f;
  Plane<float> weight(8, 1, 1, 3.0f);
  composite(a, weight, b, 1.0f);
  EXPECT_EQ(a.colour.at(1, 0), 99);  // nearer wins
  EXPECT_EQ(a.colour.at(2, 0), 62);  // 50 + (99 − 50)·1/(3 + 1), rounded
  EXPECT_FLOAT_EQ(weight.at(2, 0), 4.0f);
  fill_holes_from_background(a);
  for (int x = 3; x <= 5; ++x) {
    EXPECT_EQ(a.colour.at(x, 0), 62) << "background side (x = 2), not the foreground at x = 6";
    EXPECT_TRUE(a.holes.at(x, 0)) << "still marked as synthesised";
  }
}

// Large references are fitted on a regular subsample (every third sample of every third row
// at 1024x768): the same correction, within the same bounds.
TEST(Exposure, FitOnASubsampleOfLargeReferencesUndoesAGainAndOffset) {
  const synth::Scene scene = synth::make_scene("boxes").value();
  const synth::Rig rig = synth::default_rig(scene, 1024, 768);
  synth::Rendering l = synth::render(scene, rig.left), r = synth::render(scene, rig.right);
  for (std::size_t i = 0; i < r.colour.size(); ++i)
    r.colour.data()[i] = std::uint8_t(std::lround(0.8 * r.colour.data()[i] + 10));
  const ExposureCorrection c =
      fit_exposure(Reference::create(rig.left, l.colour, l.delta).value(),
                   Reference::create(rig.right, r.colour, r.delta).value());
  EXPECT_GT(c.samples, 20000);
  EXPECT_LT(c.samples, 1024 * 768 / 4) << "fitted on a subsample";
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(c.gain[k], 1.25, 0.03) << k;
    EXPECT_NEAR(c.offset[k], -12.5, 3.0) << k;
  }
}

TEST(Exposure, FitBetweenReferencesUndoesAGainAndOffset) {
  const synth::Scene scene = synth::make_scene("boxes").value();
  const synth::Rig rig = synth::default_rig(scene, 320, 240);
  synth::Rendering l = synth::render(scene, rig.left), r = synth::render(scene, rig.right);
  for (std::size_t i = 0; i < r.colour.size(); ++i)  // the right camera exposes darker
    r.colour.data()[i] = std::uint8_t(std::lround(0.8 * r.colour.data()[i] + 10));
  const Reference left = Reference::create(rig.left, l.colour, l.delta).value();
  const Reference right = Reference::create(rig.right, r.colour, r.delta).value();
  const ExposureCorrection c = fit_exposure(left, right);
  EXPECT_GT(c.samples, 20000);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(c.gain[k], 1.25, 0.03) << k;
    EXPECT_NEAR(c.offset[k], -12.5, 3.0) << k;
  }
  // After correction the right reference warped into the left view matches it again.
  const Reference corrected = apply_exposure(right, c);
  const Mask everywhere(320, 240, 1, 1);
  const WarpedImage before = warp(right, rig.left), after = warp(corrected, rig.left);
  const double psnr_before =
      testing::masked_psnr(before.colour, left.colour(), everywhere, before.holes).psnr_db;
  const double psnr_after =
      testing::masked_psnr(after.colour, left.colour(), everywhere, after.holes).psnr_db;
  EXPECT_GT(psnr_after, psnr_before + 3);
  // Identical exposures fit the identity.
  const ExposureCorrection same = fit_exposure(
      left, Reference::create(rig.right, synth::render(scene, rig.right).colour, r.delta).value());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(same.gain[k], 1.0, 0.02);
}

}  // namespace
}  // namespace stereocast
