// The encoder end to end on synthetic pairs whose δ is exact (the renderer's), and its
// refusals of inputs it cannot encode (pairs that are not rectified:
// test_encoder_rectification.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <ostream>
#include <random>

#include "stereocast/encoder.h"
#include "stereocast/synth.h"

namespace stereocast {
namespace {

constexpr int kWidth = 480, kHeight = 360;

struct SyntheticPair {
  synth::Scene scene;
  synth::Rig rig;
  synth::Rendering left, right;
};

SyntheticPair render_pair(const char* name) {
  synth::Scene scene = synth::make_scene(name).value();
  synth::Rig rig = synth::default_rig(scene, kWidth, kHeight);
  synth::Rendering left = synth::render(scene, rig.left);
  synth::Rendering right = synth::render(scene, rig.right);
  return {std::move(scene), rig, std::move(left), std::move(right)};
}

ViewInput input_of(const char* name, const View& view, const Image& texture) {
  return ViewInput{RigCamera{name, view, {}, {}}, texture, {}};
}

// Percentage of the pixels seen by both cameras (where stereo has evidence) whose disparity
// (δ·b/|U|) is off by more than `threshold` px.
double percent_bad(const DeltaMap& estimate, const DeltaMap& truth, const Mask& seen_by_both,
                   const View& view, double baseline, double threshold) {
  const double to_px = baseline / norm(view.U());
  long bad = 0, counted = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (!seen_by_both.data()[i]) continue;
    ++counted;
    bad += std::abs(estimate.data()[i] - truth.data()[i]) * to_px > threshold;
  }
  return 100.0 * double(bad) / double(counted);
}

// Upper bounds on bad-1 / bad-2 (% of the pixels both cameras see), a little above what the
// encoder measures (boxes: a floor seen at a grazing angle with streaked texture).
struct SceneBound {
  const char* name;
  double bad1, bad2;
};
// What gtest prints for a parameter (and so what ctest lists): the scene and its bounds.
void PrintTo(const SceneBound& b, std::ostream* os) {
  *os << b.name << " (bad-1 < " << b.bad1 << "%, bad-2 < " << b.bad2 << "%)";
}

class EncoderOnScene : public testing::TestWithParam<SceneBound> {};

TEST_P(EncoderOnScene, RecoversTheExactDisparityOfBothViews) {
  const SceneBound bound = GetParam();
  const SyntheticPair p = render_pair(bound.name);
  EncodeDiagnostics diagnostics;
  auto views =
      encode_frame(input_of("left", p.rig.left, p.left.colour),
                   input_of("right", p.rig.right, p.right.colour), EncoderOptions{}, &diagnostics);
  ASSERT_TRUE(views.ok()) << views.status().to_string();
  ASSERT_EQ(views->size(), 2u);
  EXPECT_GE(diagnostics.matches.inliers, 100);
  EXPECT_LT(diagnostics.matches.residual_px, 1.0);
  EXPECT_FALSE((*views)[0].correspondences.empty());
  const double b = p.scene.baseline;
  for (int v = 0; v < 2; ++v) {
    const ReferenceView& view = (*views)[v];
    const DeltaMap& truth = v == 0 ? p.left.delta : p.right.delta;
    const Mask seen = synth::visible_from(p.scene, view.view, v == 0 ? p.rig.right : p.rig.left);
    const double bad1 = percent_bad(view.delta, truth, seen, view.view, b, 1.0);
    const double bad2 = percent_bad(view.delta, truth, seen, view.view, b, 2.0);
    std::printf("%s view %d: bad-1 %.2f%% bad-2 %.2f%%\n", bound.name, v, bad1, bad2);
    EXPECT_LT(bad1, bound.bad1) << "view " << v;
    EXPECT_LT(bad2, bound.bad2) << "view " << v;
    for (float d : std::vector<float>(view.delta.data(), view.delta.data() + view.delta.size()))
      ASSERT_TRUE(is_known_delta(d));
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, EncoderOnScene,
                         testing::Values(SceneBound{"boxes", 19, 14}, SceneBound{"slanted", 6, 5},
                                         SceneBound{"occluders", 18, 13}),
                         [](const testing::TestParamInfo<SceneBound>& param_info) {
                           return std::string(param_info.param.name);
                         });

TEST(Encoder, OutputDoesNotDependOnTheThreadCount) {
  const SyntheticPair p = render_pair("occluders");
  std::vector<std::vector<ReferenceView>> results;
  for (int threads : {1, 2, 3}) {
    EncoderOptions options;
    options.threads = threads;
    options.max_full_resolution_volume = 4e6;  // exercise the coarse-to-fine path too
    auto views = encode_frame(input_of("left", p.rig.left, p.left.colour),
                              input_of("right", p.rig.right, p.right.colour), options);
    ASSERT_TRUE(views.ok()) << views.status().to_string();
    results.push_back(std::move(views).value());
  }
  for (std::size_t i = 1; i < results.size(); ++i)
    for (int v = 0; v < 2; ++v) {
      EXPECT_EQ(std::memcmp(results[i][v].delta.data(), results[0][v].delta.data(),
                            results[0][v].delta.size() * sizeof(float)),
                0);
      EXPECT_EQ(results[i][v].correspondences.size(), results[0][v].correspondences.size());
    }
}

TEST(Encoder, CoarseToFineStaysClose) {
  const SyntheticPair p = render_pair("boxes");
  EncoderOptions options;
  options.max_full_resolution_volume = 4e6;
  auto views = encode_frame(input_of("left", p.rig.left, p.left.colour),
                            input_of("right", p.rig.right, p.right.colour), options);
  ASSERT_TRUE(views.ok()) << views.status().to_string();
  const Mask seen = synth::visible_from(p.scene, p.rig.left, p.rig.right);
  const double bad2 = percent_bad((*views)[0].delta, p.left.delta, seen, p.rig.left, 1.0, 2.0);
  std::printf("coarse-to-fine boxes: bad-2 %.2f%%\n", bad2);
  EXPECT_LT(bad2, 15.0);
}

// The live preset's ORB features give way to SIFT's where they find fewer inliers than the
// encoder needs: on the boxes pair (smooth procedural texture, few corners) a bound between
// the two counts fails ORB alone and passes the preset.
TEST(Encoder, LivePresetFallsBackToSiftWhereOrbFindsTooFewMatches) {
  const SyntheticPair p = render_pair("boxes");
  const auto inliers = [&](std::optional<FeatureKind> features, int min_inliers) {
    EncoderOptions options;
    options.preset = EncoderPreset::kLive;
    options.features = features;
    options.min_inliers = min_inliers;
    EncodeDiagnostics diagnostics;
    const auto views =
        encode_frame(input_of("left", p.rig.left, p.left.colour),
                     input_of("right", p.rig.right, p.right.colour), options, &diagnostics);
    return views.ok() ? diagnostics.matches.inliers : -1;
  };
  const int orb = inliers(FeatureKind::kOrb, 8), sift = inliers(FeatureKind::kSift, 8);
  std::printf("boxes inliers: ORB %d, SIFT %d\n", orb, sift);
  ASSERT_GT(orb, 8);
  ASSERT_GT(sift, orb + 1) << "the scene no longer separates the two";
  const int bound = orb + 1;
  EXPECT_EQ(inliers(FeatureKind::kOrb, bound), -1) << "ORB alone has too few";
  EXPECT_EQ(inliers(std::nullopt, bound), sift) << "the preset fell back to SIFT";
  EXPECT_EQ(inliers(std::nullopt, 8), orb) << "and uses ORB where it finds enough";
}

TEST(Encoder, TexturelessPairIsTooFewMatches) {
  const RigCamera l = default_left_camera(200, 150), r = default_right_camera(200, 150);
  const Image flat(200, 150, 3, 128);
  EncodeDiagnostics diagnostics;
  auto views = encode_frame({l, flat, {}}, ViewInput{r, flat, {}}, {}, &diagnostics);
  ASSERT_FALSE(views.ok());
  EXPECT_EQ(views.status().code(), ErrorCode::kTooFewMatches);
  EXPECT_NE(views.status().message().find("too few matches"), std::string::npos);
}

TEST(Encoder, UnrelatedImagesAreTooFewMatches) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> level(0, 255);
  Image a(200, 150, 3), b(200, 150, 3);
  for (std::size_t i = 0; i < a.size(); ++i)
    a.data()[i] = std::uint8_t(level(rng)), b.data()[i] = std::uint8_t(level(rng));
  EncodeDiagnostics diagnostics;
  auto views = encode_frame({default_left_camera(200, 150), a, {}},
                            ViewInput{default_right_camera(200, 150), b, {}}, {}, &diagnostics);
  ASSERT_FALSE(views.ok());
  EXPECT_EQ(views.status().code(), ErrorCode::kTooFewMatches);
}

TEST(Encoder, RefusesMismatchedSizes) {
  const Image small(100, 80, 3, 0), large(120, 80, 3, 0);
  EncodeDiagnostics diagnostics;
  auto views = encode_frame({default_left_camera(100, 80), small, {}},
                            ViewInput{default_right_camera(100, 80), large, {}}, {}, &diagnostics);
  EXPECT_EQ(views.status().code(), ErrorCode::kSizeMismatch);
}

TEST(Encoder, TinyPairsAreAClearErrorNotALibraryException) {
  // SIFT threw std::length_error on sides of 1-2 px.
  for (const auto& [w, h] : {std::pair{1, 1}, {2, 2}, {1, 40}, {40, 1}, {15, 64}}) {
    const Image tiny(w, h, 3, 100);
    auto views = encode_frame({default_left_camera(w, h), tiny, {}},
                              ViewInput{default_right_camera(w, h), tiny, {}}, {});
    ASSERT_FALSE(views.ok()) << w << "x" << h;
    EXPECT_EQ(views.status().code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(views.status().message().find("at least 16x16"), std::string::npos);
  }
  // A 1x1 view with its δ is valid: nothing to match.
  DeltaMap delta(1, 1);
  delta.at(0, 0) = 0.5f;
  auto lone = encode_frame({default_left_camera(1, 1), Image(1, 1, 3, 7), delta}, std::nullopt, {});
  ASSERT_TRUE(lone.ok()) << lone.status().to_string();
  EXPECT_EQ(lone->front().delta.at(0, 0), 0.5f);
}

TEST(Encoder, RefusesViewsItsDecoderWouldRefuse) {
  // 16400 px wide: beyond the decoder's 16384 (the encoder used to write it anyway).
  const Image wide(16400, 16, 3, 0);
  DeltaMap delta(16400, 16, 1, 1.0f);
  auto views = encode_frame({default_left_camera(16400, 16), wide, delta}, std::nullopt, {});
  ASSERT_FALSE(views.ok());
  EXPECT_EQ(views.status().code(), ErrorCode::kLimitExceeded);
  EXPECT_NE(views.status().message().find("16384"), std::string::npos);
}

TEST(Encoder, ALoneViewNeedsItsDelta) {
  const SyntheticPair p = render_pair("slanted");
  ViewInput lone = input_of("left", p.rig.left, p.left.colour);
  EXPECT_FALSE(encode_frame(lone, std::nullopt, {}).ok());
  // Given δ is used as it is, with unknown samples filled from the background side.
  DeltaMap given = p.left.delta;
  given.at(100, 100) = kUnknownDelta;
  lone.known_delta = given;
  auto views = encode_frame(lone, std::nullopt, {});
  ASSERT_TRUE(views.ok()) << views.status().to_string();
  ASSERT_EQ(views->size(), 1u);
  DeltaMap expected = given;
  ASSERT_TRUE(fill_unknown_from_background(expected));
  EXPECT_EQ((*views)[0].delta, expected);
}

TEST(Encoder, GivenDeltaForBothViewsIsNotReestimated) {
  const SyntheticPair p = render_pair("boxes");
  ViewInput l = input_of("left", p.rig.left, p.left.colour);
  ViewInput r = input_of("right", p.rig.right, p.right.colour);
  l.known_delta = p.left.delta;
  r.known_delta = p.right.delta;
  EncodeDiagnostics diagnostics;
  auto views = encode_frame(l, r, {}, &diagnostics);
  ASSERT_TRUE(views.ok());
  EXPECT_EQ((*views)[0].delta, p.left.delta);
  EXPECT_EQ((*views)[1].delta, p.right.delta);
  EXPECT_EQ(diagnostics.matches.keypoints_left, 0) << "no sparse stage was needed";
}

TEST(Encoder, SwappedRigGivesTheSameMaps) {
  const SyntheticPair p = render_pair("boxes");
  auto normal = encode_frame(input_of("left", p.rig.left, p.left.colour),
                             input_of("right", p.rig.right, p.right.colour), {});
  auto swapped = encode_frame(input_of("right", p.rig.right, p.right.colour),
                              input_of("left", p.rig.left, p.left.colour), {});
  ASSERT_TRUE(normal.ok() && swapped.ok());
  EXPECT_EQ((*normal)[0].delta, (*swapped)[1].delta);
  EXPECT_EQ((*normal)[1].delta, (*swapped)[0].delta);
  EXPECT_EQ((*swapped)[0].correspondences.front().other_view, 1);
}

}  // namespace
}  // namespace stereocast
