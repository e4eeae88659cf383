// synthesize_view's stages on scenes whose true views are known in closed form: a textured
// plane facing the cameras (δ = 1/Z everywhere), seen by references along the x-axis.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "../support/image_metrics.h"
#include "stereocast/composite.h"
#include "stereocast/exposure.h"

namespace stereocast {
namespace {

constexpr int kWidth = 160, kHeight = 96;
constexpr double kFocal = 160, kDepth = 8;  // disparity between centres 1 apart: 20 px

View camera_at(double x) { return View::pinhole(kWidth, kHeight, kFocal, {x, 0, 0}).value(); }

// Grey level of the plane at world point (X, Y): smooth, with detail that a linear
// interpolator blurs (a period of 5 px).
double plane_texture(double X, double Y) {
  const double px = X * kFocal / kDepth, py = Y * kFocal / kDepth;  // world units to pixels
  return 128 + 60 * std::sin(2 * std::numbers::pi * px / 5.0) +
         30 * std::cos(2 * std::numbers::pi * py / 7.0);
}

// What a camera at `cx` sees of the plane: colour (plus `brightness`) and δ (times `delta_scale`).
Reference plane_seen_from(double cx, double brightness = 0, double delta_scale = 1) {
  Image colour(kWidth, kHeight, 3);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const double X = cx + (x - (kWidth - 1) / 2.0) * kDepth / kFocal;
      const double Y = (y - (kHeight - 1) / 2.0) * kDepth / kFocal;
      const double v = std::clamp(plane_texture(X, Y) + brightness, 0.0, 255.0);
      for (int c = 0; c < 3; ++c) colour.at(x, y, c) = std::uint8_t(std::lround(v));
    }
  DeltaMap delta(kWidth, kHeight, 1, float(delta_scale / kDepth));
  return Reference::create(camera_at(cx), std::move(colour), std::move(delta)).value();
}

// PSNR against the true view over the columns both references see (away from the border).
double psnr_inside(const Image& test, const Image& truth) {
  Mask inside(kWidth, kHeight, 1, 0);
  for (int y = 4; y < kHeight - 4; ++y)
    for (int x = 16; x < kWidth - 16; ++x) inside.at(x, y) = 1;
  return testing::masked_psnr(test, truth, inside, Mask(kWidth, kHeight, 1, 0)).psnr_db;
}

WarpedImage synthesize(const std::vector<const Reference*>& refs, double x,
                       const SynthesisOptions& options) {
  WarpedImage out;
  SynthesisScratch scratch;
  synthesize_view(refs, camera_at(x), options, out, scratch);
  return out;
}

TEST(ViewSynthesis, BicubicBackwardFetchKeepsDetailThatFacetsBlur) {
  const Reference left = plane_seen_from(0), right = plane_seen_from(1);
  const Image truth = plane_seen_from(0.37).colour();
  SynthesisOptions forward, backward;
  forward.fetch = ColourFetch::kForwardWarp;
  const double p_forward = psnr_inside(synthesize({&left, &right}, 0.37, forward).colour, truth);
  const double p_backward = psnr_inside(synthesize({&left, &right}, 0.37, backward).colour, truth);
  std::printf("plane, 5 px texture: forward facets %.2f dB, backward bicubic %.2f dB\n", p_forward,
              p_backward);
  EXPECT_GT(p_backward, p_forward + 3);
  EXPECT_GT(p_backward, 35);
}

TEST(ViewSynthesis, RefinementRecoversAPlaneWhoseDisparityIsOffByAPixel) {
  // Both references put the plane 5% too near: 1 px of relative parallax between them.
  const Reference left = plane_seen_from(0, 0, 1.05), right = plane_seen_from(1, 0, 1.05);
  const Image truth = plane_seen_from(0.5).colour();
  SynthesisOptions refined, unrefined;
  refined.refinement.range_px = 2;
  const double p_unrefined = psnr_inside(synthesize({&left, &right}, 0.5, unrefined).colour, truth);
  const double p_refined = psnr_inside(synthesize({&left, &right}, 0.5, refined).colour, truth);
  std::printf("plane, δ 5%% off: %.2f dB unrefined, %.2f dB refined\n", p_unrefined, p_refined);
  EXPECT_GT(p_refined, p_unrefined + 6);
  EXPECT_GT(p_refined, 30);
}

TEST(ViewSynthesis, TheNearestReferenceOverrulesAForegroundItSeesThrough) {
  // The far reference claims a foreground patch (a disparity error) where the nearest one
  // sees the plane; trusting the nearest keeps the patch's colour out of the view.
  const Reference near = plane_seen_from(0);
  Reference far_ok = plane_seen_from(1);
  Image colour = far_ok.colour();
  DeltaMap delta = far_ok.delta();
  for (int y = 40; y < 56; ++y)
    for (int x = 70; x < 90; ++x) {
      delta.at(x, y) = float(2.0 / kDepth);
      for (int c = 0; c < 3; ++c) colour.at(x, y, c) = 255;
    }
  const Reference far = Reference::create(camera_at(1), colour, delta).value();
  const Image truth = plane_seen_from(0.25).colour();
  SynthesisOptions trusting, not_trusting;
  not_trusting.trust_nearest = false;
  const double p_trusting = psnr_inside(synthesize({&near, &far}, 0.25, trusting).colour, truth);
  const double p_not = psnr_inside(synthesize({&near, &far}, 0.25, not_trusting).colour, truth);
  std::printf("false foreground in the far reference: %.2f dB trusting the nearest, %.2f dB not\n",
              p_trusting, p_not);
  EXPECT_GT(p_trusting, p_not + 5);
  EXPECT_GT(p_trusting, 35);
}

TEST(ViewSynthesis, AForegroundTheNearestReferenceSeesStays) {
  // Both references see a square nearer than the plane: it is no error, and is drawn.
  std::vector<Reference> refs;
  for (double cx : {0.0, 1.0}) {
    const Reference plane = plane_seen_from(cx);
    Image colour = plane.colour();
    DeltaMap delta = plane.delta();
    const double square_depth = kDepth / 2, shift = -cx * kFocal / square_depth;  // its disparity
    for (int y = 40; y < 56; ++y)
      for (int x = 60; x < 80; ++x) {
        const int xs = int(std::lround(x + shift + 20));
        if (xs < 0 || xs >= kWidth) continue;
        delta.at(xs, y) = float(1 / square_depth);
        for (int c = 0; c < 3; ++c) colour.at(xs, y, c) = 250;
      }
    refs.push_back(Reference::create(camera_at(cx), colour, delta).value());
  }
  const WarpedImage out = synthesize({&refs[0], &refs[1]}, 0.25, SynthesisOptions{});
  const int x_centre = int(std::lround(70 + 20 - 0.25 * kFocal / (kDepth / 2)));
  EXPECT_EQ(out.colour.at(x_centre, 48), 250);
  EXPECT_NEAR(out.delta.at(x_centre, 48), 2 / kDepth, 1e-3);
}

TEST(ViewSynthesis, ExposureReturnsToTheInterpolatedCameraExposure) {
  // The right camera exposes 20 grey levels brighter; its texture was corrected to the left's.
  const Reference left = plane_seen_from(0), right_raw = plane_seen_from(1, 20);
  ExposureCorrection applied_right;
  for (int c = 0; c < 3; ++c) applied_right.offset[c] = -20;
  const Reference right = apply_exposure(right_raw, applied_right);
  SynthesisOptions options;
  options.exposure = {ExposureCorrection{}, applied_right};
  const WarpedImage common = synthesize({&left, &right}, 0.5, SynthesisOptions{});
  const WarpedImage restored = synthesize({&left, &right}, 0.5, options);
  double shift = 0;
  for (std::size_t i = 0; i < common.colour.size(); ++i)
    shift += double(restored.colour.data()[i]) - common.colour.data()[i];
  EXPECT_NEAR(shift / double(common.colour.size()), 10.0, 0.5);  // half way between the two
}

TEST(Exposure, AtAViewIsTheWeightedMeanOfTheInverseCorrections) {
  ExposureCorrection a, b;  // b maps its reference's v onto the common exposure as 0.8·v + 10
  for (int c = 0; c < 3; ++c) b.gain[c] = 0.8, b.offset[c] = 10;
  const ExposureCorrection applied[] = {a, b};
  const double weights[] = {3, 1};
  const ExposureCorrection at = exposure_at_view(applied, weights);
  for (int c = 0; c < 3; ++c) {
    const double u = 100;  // common exposure -> 0.75·u + 0.25·(u − 10)/0.8
    EXPECT_NEAR(corrected(at, c, u), 0.75 * u + 0.25 * (u - 10) / 0.8, 1e-9);
  }
  const double only_a[] = {1, 0};
  EXPECT_NEAR(exposure_at_view(applied, only_a).gain[0], 1.0, 1e-12);
}

}  // namespace
}  // namespace stereocast
