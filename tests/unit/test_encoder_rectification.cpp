// The encoder on pairs that are not rectified: a calibrated toed-in rig (rotated to a common
// orientation and resampled) against the renderer's exact δ, the same images without their
// rig (homographies from the matches), and a rig no rotation can rectify.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>

#include "stereocast/encoder.h"
#include "stereocast/synth.h"

namespace stereocast {
namespace {

constexpr int kWidth = 480, kHeight = 360;
constexpr double kToeIn = 3.0 * 3.14159265358979 / 180.0;

// The default rig's centres, each camera turned by `toe_in` toward the other.
struct ToedInPair {
  synth::Scene scene;
  View left, right;
  synth::Rendering left_image, right_image;
};

View turned_camera(const Vec3& C, double yaw) {
  Mat3 K = Mat3::identity();
  K(0, 0) = K(1, 1) = kWidth;
  K(0, 2) = (kWidth - 1) / 2.0;
  K(1, 2) = (kHeight - 1) / 2.0;
  // rotation() turns camera axes into world axes; R is world -> camera.
  const Mat3 R = synth::rotation({0, 1, 0}, yaw).transposed();
  return View::from_krc(K, R, C, kWidth, kHeight).value();
}

ToedInPair toed_in_pair(const char* name, double toe_in) {
  synth::Scene scene = synth::make_scene(name).value();
  const View left = turned_camera({0, 0, 0}, toe_in);
  const View right = turned_camera({scene.baseline, 0, 0}, -toe_in);
  synth::Rendering l = synth::render(scene, left);
  synth::Rendering r = synth::render(scene, right);
  return {std::move(scene), left, right, std::move(l), std::move(r)};
}

ViewInput input_of(const char* name, const View& view, const Image& texture) {
  return ViewInput{RigCamera{name, view, {}, {}}, texture, {}};
}

struct ErrorSummary {
  double bad1 = 0, bad2 = 0, median_px = 0;
};

// Errors in pixels of disparity (δ·f·b) on the pixels both cameras see.
ErrorSummary errors(const DeltaMap& estimate, const DeltaMap& truth, const Mask& seen,
                    double f_times_b) {
  std::vector<double> e;
  for (std::size_t i = 0; i < truth.size(); ++i)
    if (seen.data()[i]) e.push_back(std::abs(estimate.data()[i] - truth.data()[i]) * f_times_b);
  ErrorSummary s;
  for (double v : e) s.bad1 += v > 1.0, s.bad2 += v > 2.0;
  s.bad1 *= 100.0 / double(e.size());
  s.bad2 *= 100.0 / double(e.size());
  std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(e.size() / 2), e.end());
  s.median_px = e[e.size() / 2];
  return s;
}

double correlation(const DeltaMap& a, const DeltaMap& b, const Mask& seen) {
  double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!seen.data()[i]) continue;
    const double x = a.data()[i], y = b.data()[i];
    n += 1, sa += x, sb += y, saa += x * x, sbb += y * y, sab += x * y;
  }
  const double cov = sab / n - sa / n * sb / n;
  return cov / std::sqrt((saa / n - sa / n * sa / n) * (sbb / n - sb / n * sb / n));
}

// Upper bounds a little above what the encoder measures (bad-1 / bad-2 %: boxes 19.5 / 13.8,
// slanted 3.6 / 2.1, occluders 17.1 / 10.3 for the worse view); the rectified rig measures
// about the same (test_encoder_pipeline.cpp): resampling costs little.
struct SceneBound {
  const char* name;
  double bad1, bad2;
};
// What gtest prints for a parameter (and so what ctest lists): the scene and its bounds.
void PrintTo(const SceneBound& b, std::ostream* os) {
  *os << b.name << " (bad-1 < " << b.bad1 << "%, bad-2 < " << b.bad2 << "%)";
}

class ToedInRig : public testing::TestWithParam<SceneBound> {};

TEST_P(ToedInRig, RecoversTheExactDeltaOfBothOriginalViews) {
  const SceneBound bound = GetParam();
  const ToedInPair p = toed_in_pair(bound.name, kToeIn);
  EncodeDiagnostics diagnostics;
  auto views = encode_frame(input_of("left", p.left, p.left_image.colour),
                            input_of("right", p.right, p.right_image.colour), EncoderOptions{},
                            &diagnostics);
  ASSERT_TRUE(views.ok()) << views.status().to_string();
  ASSERT_FALSE(diagnostics.notes.empty());
  EXPECT_NE(diagnostics.notes.back().find("not a rectified pair"), std::string::npos);
  for (int v = 0; v < 2; ++v) {
    const ReferenceView& view = (*views)[v];
    EXPECT_EQ(max_abs_difference(view.view.P(), (v == 0 ? p.left : p.right).P()), 0.0)
        << "the original cameras are kept";
    const DeltaMap& truth = v == 0 ? p.left_image.delta : p.right_image.delta;
    const Mask seen = synth::visible_from(p.scene, view.view, v == 0 ? p.right : p.left);
    const ErrorSummary e = errors(view.delta, truth, seen, kWidth * p.scene.baseline);
    std::printf("toed-in %s view %d: bad-1 %.2f%% bad-2 %.2f%% median %.3f px\n", bound.name, v,
                e.bad1, e.bad2, e.median_px);
    EXPECT_LT(e.bad1, bound.bad1) << "view " << v;
    EXPECT_LT(e.bad2, bound.bad2) << "view " << v;
    EXPECT_LT(e.median_px, 0.5) << "view " << v;
    for (std::size_t i = 0; i < view.delta.size(); ++i)
      ASSERT_TRUE(is_known_delta(view.delta.data()[i]));
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ToedInRig,
                         testing::Values(SceneBound{"boxes", 22, 16}, SceneBound{"slanted", 5, 3.5},
                                         SceneBound{"occluders", 20, 13}),
                         [](const testing::TestParamInfo<SceneBound>& param_info) {
                           return std::string(param_info.param.name);
                         });

TEST(ToedInRigSwapped, GivesTheSameMaps) {
  const ToedInPair p = toed_in_pair("slanted", kToeIn);
  auto normal = encode_frame(input_of("left", p.left, p.left_image.colour),
                             input_of("right", p.right, p.right_image.colour), {});
  auto swapped = encode_frame(input_of("right", p.right, p.right_image.colour),
                              input_of("left", p.left, p.left_image.colour), {});
  ASSERT_TRUE(normal.ok() && swapped.ok());
  EXPECT_EQ((*normal)[0].delta, (*swapped)[1].delta);
  EXPECT_EQ((*normal)[1].delta, (*swapped)[0].delta);
}

TEST(ToedInImages, WithoutTheirRigAreRectifiedFromTheMatches) {
  const ToedInPair p = toed_in_pair("slanted", kToeIn);
  EncodeDiagnostics diagnostics;
  auto views =
      encode_frame({default_left_camera(kWidth, kHeight), p.left_image.colour, {}},
                   ViewInput{default_right_camera(kWidth, kHeight), p.right_image.colour, {}},
                   EncoderOptions{}, &diagnostics);
  ASSERT_TRUE(views.ok()) << views.status().to_string();
  ASSERT_FALSE(diagnostics.notes.empty());
  EXPECT_NE(diagnostics.notes.back().find("homographies"), std::string::npos);
  // Without calibration δ is the rectified disparity in the default cameras' model: it
  // orders the scene as the exact δ does (measured: 0.86 and 0.89), not more.
  for (int v = 0; v < 2; ++v) {
    const Mask seen =
        synth::visible_from(p.scene, v == 0 ? p.left : p.right, v == 0 ? p.right : p.left);
    const double r =
        correlation((*views)[v].delta, v == 0 ? p.left_image.delta : p.right_image.delta, seen);
    std::printf("uncalibrated view %d: correlation with the exact δ %.3f\n", v, r);
    EXPECT_GT(r, 0.8) << "view " << v;
  }
}

TEST(NonRectifiedRig, BaselineAlongTheViewIsUnsupported) {
  const ToedInPair p = toed_in_pair("boxes", 0.0);
  const View ahead = turned_camera({0, 0, 2}, 0.0);
  EncodeDiagnostics diagnostics;
  auto views = encode_frame(input_of("left", p.left, p.left_image.colour),
                            input_of("ahead", ahead, p.right_image.colour), {}, &diagnostics);
  ASSERT_FALSE(views.ok());
  EXPECT_EQ(views.status().code(), ErrorCode::kUnsupportedInput);
}

}  // namespace
}  // namespace stereocast
