// The warp engine against the synthetic renderer's ground truth and the plain Z-buffer warp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "../support/image_metrics.h"
#include "stereocast/synth.h"
#include "stereocast/warp.h"

namespace stereocast {
namespace {

constexpr int kWidth = 480, kHeight = 360;

struct SceneFixture {
  synth::Scene scene;
  synth::Rig rig;
  Reference left;
};

SceneFixture make_fixture(const std::string& name) {
  synth::Scene scene = synth::make_scene(name).value();
  synth::Rig rig = synth::default_rig(scene, kWidth, kHeight);
  synth::Rendering r = synth::render(scene, rig.left);
  Reference left = Reference::create(rig.left, std::move(r.colour), std::move(r.delta)).value();
  return {std::move(scene), rig, std::move(left)};
}

const SceneFixture& fixture(const std::string& name) {
  static std::map<std::string, SceneFixture> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, make_fixture(name)).first;
  return it->second;
}

View camera_at(const Vec3& C, double yaw = 0) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Mat3 R = Mat3::from_rows({c, 0, -s}, {0, 1, 0}, {s, 0, c});  // world -> camera
  const Mat3 K = Mat3::from_rows({double(kWidth), 0, (kWidth - 1) / 2.0},
                                 {0, double(kWidth), (kHeight - 1) / 2.0}, {0, 0, 1});
  return View::from_krc(K, R, C, kWidth, kHeight).value();
}

TEST(Warp, IdentityReproducesTheReferenceExactly) {
  const Reference& ref = fixture("boxes").left;
  for (Reconstruction method :
       {Reconstruction::kPoints, Reconstruction::kSplats, Reconstruction::kFacets}) {
    WarpOptions options;
    options.reconstruction = method;
    const WarpedImage out = warp(ref, ref.view(), options);
    EXPECT_EQ(out.colour, ref.colour()) << int(method);
    EXPECT_EQ(out.delta, ref.delta()) << int(method);
    EXPECT_EQ(out.hole_fraction(), 0.0) << int(method);
  }
}

TEST(Warp, PointSplatsAgreeWithTheZBufferReference) {
  for (const std::string& name : synth::scene_names()) {
    const SceneFixture& f = fixture(name);
    for (const View& desired : {camera_at({0.2, 0, 0}), camera_at({0.3, -0.1, 0.4}),
                                camera_at({-0.2, 0.1, -0.5}), camera_at({0.1, 0, 0.2}, 0.05)}) {
      WarpOptions options;
      options.reconstruction = Reconstruction::kPoints;
      const WarpedImage painter = warp(f.left, desired, options);
      const WarpedImage zbuffer = warp_reference_zbuffer(f.left, desired);
      long covered = 0, differ = 0;
      for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
          if (painter.holes.at(x, y) != zbuffer.holes.at(x, y)) ++differ;
          if (painter.holes.at(x, y)) continue;
          ++covered;
          // The same surface may be represented by either of two merged samples; a clearly
          // different δ' means the two chose different surfaces.
          const float a = painter.delta.at(x, y), b = zbuffer.delta.at(x, y);
          if (std::abs(a - b) > 0.05f * std::max(a, b)) ++differ;
        }
      // Only pixels where rounding merges samples of different rays may differ.
      EXPECT_LT(double(differ), 0.002 * double(covered)) << name;
      EXPECT_GT(covered, kWidth * kHeight / 2) << name;
    }
  }
}

struct QualityCase {
  const char* label;
  Vec3 centre;
  double yaw;
};

const QualityCase kQualityCases[] = {
    {"between the pair", {0.2, 0, 0}, 0},
    {"toward the scene", {0.1, 0.05, 0.5}, 0},
    {"behind the reference", {0.05, -0.05, -0.6}, 0},
    {"beyond the baseline, turned", {-0.3, 0.05, 0}, 0.04},
};

// The co-visible pixels whose 3x3 neighbourhood in the ground truth shows one surface. A
// silhouette or crease is point-sampled, not band-limited, so a sub-pixel shift of it costs a
// full-contrast error: those pixels measure edge placement, not resampling, and are reported
// apart.
Mask interior_of(const Mask& seen, const Plane<int>& surface) {
  Mask interior = seen;
  for (int y = 0; y < seen.height(); ++y)
    for (int x = 0; x < seen.width(); ++x) {
      if (!seen.at(x, y)) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (surface.contains(x + dx, y + dy) && surface.at(x + dx, y + dy) != surface.at(x, y))
            interior.at(x, y) = 0;
    }
  return interior;
}

struct QualityBounds {
  double interior_floor, all_floor, ceiling;  // PSNR, dB
  double max_uncovered;                       // fraction of the co-visible pixels left as holes
  double max_wrong_delta;  // fraction of the covered co-visible pixels with δ' off by > 1%
};

// Warped views against the renderer's ground truth, on the pixels the reference also sees.
void check_quality(Reconstruction method, const QualityBounds& bounds) {
  WarpOptions options;
  options.reconstruction = method;
  for (const std::string& name : synth::scene_names()) {
    const SceneFixture& f = fixture(name);
    for (const QualityCase& c : kQualityCases) {
      const View desired = camera_at(c.centre, c.yaw);
      const synth::Rendering truth = synth::render(f.scene, desired);
      const Mask seen = synth::visible_from(f.scene, desired, f.rig.left);
      const WarpedImage out = warp(f.left, desired, options);
      const testing::MaskedError e =
          testing::masked_psnr(out.colour, truth.colour, seen, out.holes);
      const testing::MaskedError inner = testing::masked_psnr(
          out.colour, truth.colour, interior_of(seen, truth.surface), out.holes);
      const double uncovered = double(e.uncovered) / double(e.counted + e.uncovered);
      std::printf(
          "%-10s %-28s PSNR %.2f dB interior (%ld px), %.2f dB all co-visible; "
          "holes %.2f%% of the image, %.3f%% of the co-visible pixels\n",
          name.c_str(), c.label, inner.psnr_db, inner.counted, e.psnr_db, 100 * out.hole_fraction(),
          100 * uncovered);
      const std::string where = name + ", " + c.label;
      EXPECT_GT(inner.psnr_db, bounds.interior_floor) << where;
      EXPECT_GT(e.psnr_db, bounds.all_floor) << where;
      EXPECT_LT(inner.psnr_db, bounds.ceiling) << where << ": suspiciously exact";
      EXPECT_LT(uncovered, bounds.max_uncovered) << where;
      // δ' is the desired view's own generalized disparity.
      long delta_checked = 0, delta_bad = 0;
      for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
          if (!seen.at(x, y) || out.holes.at(x, y)) continue;
          ++delta_checked;
          const double t = truth.delta.at(x, y), w = out.delta.at(x, y);
          if (std::abs(w - t) > 0.01 * t) ++delta_bad;
        }
      EXPECT_LT(double(delta_bad), bounds.max_wrong_delta * double(delta_checked))
          << name << ", " << c.label;
    }
  }
}

TEST(WarpQuality, FacetsMatchGroundTruth) {
  check_quality(Reconstruction::kFacets, {.interior_floor = 38,
                                          .all_floor = 32,
                                          .ceiling = 60,
                                          .max_uncovered = 0.01,
                                          .max_wrong_delta = 0.01});
}
TEST(WarpQuality, SplatsMatchGroundTruth) {
  check_quality(Reconstruction::kSplats, {.interior_floor = 36,
                                          .all_floor = 32,
                                          .ceiling = 60,
                                          .max_uncovered = 0.02,
                                          .max_wrong_delta = 0.01});
}
TEST(WarpQuality, PointsMatchGroundTruth) {
  // Point samples leave cracks wherever the warp magnifies, and the background shows through
  // the cracks of the foreground: looser bounds, still ones that catch a wrong warp.
  check_quality(Reconstruction::kPoints, {.interior_floor = 30,
                                          .all_floor = 30,
                                          .ceiling = 60,
                                          .max_uncovered = 0.25,
                                          .max_wrong_delta = 0.05});
}

TEST(Warp, FacetMeshBreaksAtDepthDiscontinuities) {
  // Disoccluded pixels (seen by the desired view, hidden from the reference) must stay holes,
  // not be bridged by a rubber sheet from foreground to background.
  const SceneFixture& f = fixture("occluders");
  const View desired = camera_at({0.35, 0, 0});
  const Mask seen = synth::visible_from(f.scene, desired, f.rig.left);
  const auto bridged_fraction = [&](const WarpOptions& options) {
    const WarpedImage out = warp(f.left, desired, options);
    long hidden = 0, covered = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
        if (!seen.at(x, y)) {
          ++hidden;
          covered += !out.holes.at(x, y);
        }
    return double(covered) / double(hidden);
  };
  WarpOptions unbroken;
  unbroken.break_relative_delta = 1e9;  // never break
  const double with_breaks = bridged_fraction(WarpOptions{});
  const double without = bridged_fraction(unbroken);
  std::printf("disoccluded pixels covered: %.1f%% with mesh breaks, %.1f%% without\n",
              100 * with_breaks, 100 * without);
  EXPECT_LT(with_breaks, 0.15);
  EXPECT_GT(without, 0.6);
}

TEST(Warp, ResultDoesNotDependOnTheScaleOfP) {
  // (P, δ) and (s·P, s·δ) are the same reference: the warp, its holes and the breaks agree.
  const SceneFixture& f = fixture("occluders");
  const View desired = camera_at({0.3, -0.05, 0.2});
  for (double s : {1e-3, 1e3}) {
    const View scaled_view =
        View::from_p(f.left.view().C(), f.left.view().P() * s, kWidth, kHeight).value();
    DeltaMap scaled_delta = f.left.delta();
    for (std::size_t i = 0; i < scaled_delta.size(); ++i) scaled_delta.data()[i] *= float(s);
    const Reference scaled = Reference::create(scaled_view, f.left.colour(), scaled_delta).value();
    const WarpedImage a = warp(f.left, desired), b = warp(scaled, desired);
    long differ = 0;
    for (std::size_t i = 0; i < a.holes.size(); ++i)
      differ += a.holes.data()[i] != b.holes.data()[i];
    EXPECT_LT(differ, 50) << "scale " << s;  // float rounding of δ may flip a handful of ties
  }
}

TEST(Warp, PointsAtInfinityFollowTheRotationOnly) {
  // δ = 0 everywhere and C' = C: the warp is the homography P'⁻¹·P, whatever the order.
  const View ref_view = camera_at({0, 0, 0});
  Image colour(kWidth, kHeight, 3, 128);
  colour.at(100, 80, 0) = 255;
  const Reference ref =
      Reference::create(ref_view, colour, DeltaMap(kWidth, kHeight, 1, 0.0f)).value();
  const View desired = camera_at({0, 0, 0}, 0.1);
  WarpOptions options;
  options.reconstruction = Reconstruction::kPoints;
  const WarpedImage out = warp(ref, desired, options);
  const Vec3 xh = desired.P_inverse() * ref_view.ray(100, 80);
  const int px = int(std::floor(xh.x / xh.z + 0.5)), py = int(std::floor(xh.y / xh.z + 0.5));
  EXPECT_EQ(out.colour.at(px, py, 0), 255);
  EXPECT_EQ(out.delta.at(px, py), 0.0f);
  // The point kernel works in single precision, the Z-buffer reference in double: a pixel
  // may differ only where a sample lands within float rounding of a pixel boundary.
  const WarpedImage reference = warp_reference_zbuffer(ref, desired);
  // Measured: 8 differing values (hole flags and colour bytes) of 172 800 pixels.
  std::size_t differ = 0;
  for (std::size_t i = 0; i < out.holes.size(); ++i)
    differ += out.holes.data()[i] != reference.holes.data()[i];
  for (std::size_t i = 0; i < out.colour.size(); ++i)
    differ += out.colour.data()[i] != reference.colour.data()[i];
  EXPECT_LE(differ, out.holes.size() / 5000);
}

TEST(Warp, PointsBehindTheDesiredViewAreDropped) {
  const Reference& ref = fixture("boxes").left;
  // Turned around: everything the reference sees is behind the desired camera.
  const View backward = camera_at({0, 0, 0}, M_PI);
  for (Reconstruction method :
       {Reconstruction::kPoints, Reconstruction::kSplats, Reconstruction::kFacets}) {
    WarpOptions options;
    options.reconstruction = method;
    EXPECT_EQ(warp(ref, backward, options).hole_fraction(), 1.0);
  }
  // A wide-angle camera turned sideways: part of the scene is behind it, part visible.
  const Mat3 K =
      Mat3::from_rows({100, 0, (kWidth - 1) / 2.0}, {0, 100, (kHeight - 1) / 2.0}, {0, 0, 1});
  const Mat3 R = Mat3::from_rows({0, 0, -1}, {0, 1, 0}, {1, 0, 0});
  const View wide = View::from_krc(K, R, {0, 0, 0}, kWidth, kHeight).value();
  const WarpedImage side = warp(ref, wide);
  EXPECT_GT(side.hole_fraction(), 0.3);
  EXPECT_LT(side.hole_fraction(), 1.0);
}

TEST(Warp, UnknownDeltaLeavesHoles) {
  const Reference& full = fixture("slanted").left;
  DeltaMap delta = full.delta();
  for (int y = 100; y < 140; ++y)
    for (int x = 200; x < 260; ++x) delta.at(x, y) = kUnknownDelta;
  const Reference ref = Reference::create(full.view(), full.colour(), delta).value();
  const WarpedImage out = warp(ref, ref.view());
  EXPECT_TRUE(out.holes.at(230, 120));
  EXPECT_TRUE(std::isnan(out.delta.at(230, 120)));
  EXPECT_FALSE(out.holes.at(10, 10));
}

TEST(Warp, MismatchedPlanesAreAClearError) {
  const View v = camera_at({0, 0, 0});
  const auto bad_delta =
      Reference::create(v, Image(kWidth, kHeight, 3), DeltaMap(kWidth / 2, kHeight));
  ASSERT_FALSE(bad_delta.ok());
  EXPECT_EQ(bad_delta.status().code(), ErrorCode::kSizeMismatch);
  EXPECT_NE(bad_delta.status().message().find("240x360"), std::string::npos);
  const auto bad_colour =
      Reference::create(v, Image(kWidth, kHeight + 1, 3), DeltaMap(kWidth, kHeight));
  EXPECT_EQ(bad_colour.status().code(), ErrorCode::kSizeMismatch);
  const auto grey = Reference::create(v, Image(kWidth, kHeight, 1), DeltaMap(kWidth, kHeight));
  EXPECT_EQ(grey.status().code(), ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace stereocast
