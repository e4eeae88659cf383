// Lens distortion: a rendered rectified pair seen through a synthetic radial-tangential lens
// is undistorted back onto its ideal cameras (textures and rows of matches as the ideal pair's),
// and the real case, EuRoC's calibrated rig, when ../shared/data holds it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "rectification.h"
#include "stereocast/encoder.h"
#include "stereocast/image_io.h"
#include "stereocast/rig_file.h"
#include "stereocast/synth.h"
#include "undistortion.h"

namespace stereocast {
namespace {

constexpr int kWidth = 480, kHeight = 360;
constexpr double kFocal = 400;  // a wider field than the default rig's, so that the lens bends
const LensDistortion kLens{-0.3, 0.08, 0.0015, -0.001, 0, false};

Mat3 intrinsics(int width, int height) {
  Mat3 K = Mat3::identity();
  K(0, 0) = K(1, 1) = kFocal;
  K(0, 2) = (width - 1) / 2.0;
  K(1, 2) = (height - 1) / 2.0;
  return K;
}

// The ideal point the lens images at the distorted normalised point (xd, yd) (Newton).
void undistort_point(const LensDistortion& lens, double xd, double yd, double& x, double& y) {
  x = xd, y = yd;
  for (int i = 0; i < 20; ++i) {
    double fx, fy, ax, ay, bx, by;
    const double h = 1e-7;
    lens.distort(x, y, fx, fy);
    lens.distort(x + h, y, ax, ay);
    lens.distort(x, y + h, bx, by);
    const double j00 = (ax - fx) / h, j10 = (ay - fy) / h, j01 = (bx - fx) / h, j11 = (by - fy) / h;
    const double det = j00 * j11 - j01 * j10, ex = xd - fx, ey = yd - fy;
    x += (j11 * ex - j01 * ey) / det;
    y += (j00 * ey - j10 * ex) / det;
  }
}

using Colour3 = std::array<double, 3>;

Colour3 bilinear(const Image& image, double x, double y) {
  const int x0 = std::clamp(int(std::floor(x)), 0, image.width() - 2);
  const int y0 = std::clamp(int(std::floor(y)), 0, image.height() - 2);
  const double fx = std::clamp(x - x0, 0.0, 1.0), fy = std::clamp(y - y0, 0.0, 1.0);
  Colour3 out;
  for (int c = 0; c < 3; ++c)
    out[c] = (1 - fy) * ((1 - fx) * image.at(x0, y0, c) + fx * image.at(x0 + 1, y0, c)) +
             fy * ((1 - fx) * image.at(x0, y0 + 1, c) + fx * image.at(x0 + 1, y0 + 1, c));
  return out;
}

struct DistortedView {
  RigCamera camera;        // the ideal K, R, C with the lens
  Image ideal, distorted;  // the ideal camera's rendering, and what the lens makes of it
  DeltaMap ideal_delta;
};

// A camera at `C` rendered ideally (on a canvas half as large again, since a barrel lens sees
// more than its ideal view) and through kLens.
DistortedView distorted_view(const synth::Scene& scene, const char* name, const Vec3& C) {
  const Mat3 K = intrinsics(kWidth, kHeight);
  const int cw = kWidth * 3 / 2, ch = kHeight * 3 / 2;
  const int ox = (cw - kWidth) / 2, oy = (ch - kHeight) / 2;
  const View canvas = View::from_krc(intrinsics(cw, ch), Mat3::identity(), C, cw, ch).value();
  const synth::Rendering wide = synth::render(scene, canvas);
  DistortedView v{RigCamera{name, View::from_krc(K, Mat3::identity(), C, kWidth, kHeight).value(),
                            K, Mat3::identity(), kLens},
                  Image(kWidth, kHeight, 3), Image(kWidth, kHeight, 3), DeltaMap(kWidth, kHeight)};
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      for (int c = 0; c < 3; ++c) v.ideal.at(x, y, c) = wide.colour.at(x + ox, y + oy, c);
      v.ideal_delta.at(x, y) = wide.delta.at(x + ox, y + oy);
      double ix, iy;
      undistort_point(kLens, (x - K(0, 2)) / kFocal, (y - K(1, 2)) / kFocal, ix, iy);
      const Colour3 c =
          bilinear(wide.colour, ix * kFocal + (cw - 1) / 2.0, iy * kFocal + (ch - 1) / 2.0);
      for (int k = 0; k < 3; ++k)
        v.distorted.at(x, y, k) =
            static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.0, 255.0)));
    }
  return v;
}

double psnr_interior(const Image& a, const Image& b, int margin) {
  double sum = 0;
  long n = 0;
  for (int y = margin; y < a.height() - margin; ++y)
    for (int x = margin; x < a.width() - margin; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = double(a.at(x, y, c)) - double(b.at(x, y, c));
        sum += d * d, ++n;
      }
  return 10 * std::log10(255.0 * 255.0 / (sum / double(n)));
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

TEST(Undistortion, EncodeFrameUndoesALensItself) {
  // A library caller passes the cameras with their lens: the views come back ideal, with the
  // textures the Undistorter gives.
  const synth::Scene scene = synth::make_scene("boxes").value();
  const DistortedView left = distorted_view(scene, "left", {0, 0, 0});
  const DistortedView right = distorted_view(scene, "right", {scene.baseline, 0, 0});
  EncodeDiagnostics diagnostics;
  const auto views =
      encode_frame(ViewInput{left.camera, left.distorted, {}},
                   ViewInput{right.camera, right.distorted, {}}, EncoderOptions{}, &diagnostics);
  ASSERT_TRUE(views.ok()) << views.status().to_string();
  const Undistorter ul = Undistorter::make(left.camera).value();
  const ViewInput expected = ul.apply(ViewInput{left.camera, left.distorted, {}}).value();
  EXPECT_EQ((*views)[0].texture, expected.texture);
  EXPECT_EQ((*views)[0].view.P(), left.camera.view.P());
  EXPECT_LT(diagnostics.matches.median_row_offset_px, 0.5);
}

TEST(Undistortion, RecoversTheIdealPairOfASyntheticLens) {
  const synth::Scene scene = synth::make_scene("boxes").value();
  const DistortedView left = distorted_view(scene, "left", {0, 0, 0});
  const DistortedView right = distorted_view(scene, "right", {scene.baseline, 0, 0});
  const Undistorter ul = Undistorter::make(left.camera).value();
  const Undistorter ur = Undistorter::make(right.camera).value();
  EXPECT_FALSE(ul.camera().distortion.has_value());
  const ViewInput a = ul.apply(ViewInput{left.camera, left.distorted, left.ideal_delta}).value();
  const ViewInput b = ur.apply(ViewInput{right.camera, right.distorted, {}}).value();
  // The stream's camera is the ideal one: the same view, no lens.
  EXPECT_EQ(a.camera.view.P(), left.camera.view.P());
  EXPECT_FALSE(a.camera.distortion.has_value());
  // Two bilinear resamplings of a band-limited texture: close to the ideal rendering.
  const double psnr = psnr_interior(a.texture, left.ideal, 8);
  std::printf("undistorted vs ideal texture: %.1f dB (distorted vs ideal: %.1f dB)\n", psnr,
              psnr_interior(left.distorted, left.ideal, 8));
  EXPECT_GT(psnr, 35.0);
  EXPECT_LT(psnr_interior(left.distorted, left.ideal, 8), 25.0);

  EncodeDiagnostics ideal, undistorted, ignored;
  ASSERT_TRUE(encode_frame(a, b, EncoderOptions{}, &undistorted).ok());
  ASSERT_TRUE(encode_frame(ViewInput{ul.camera(), left.ideal, {}},
                           ViewInput{ur.camera(), right.ideal, {}}, EncoderOptions{}, &ideal)
                  .ok());
  // The distorted images taken as pinhole ones: their rows do not line up.
  (void)encode_frame(ViewInput{ul.camera(), left.distorted, {}},
                     ViewInput{ur.camera(), right.distorted, {}}, EncoderOptions{}, &ignored);
  std::printf(
      "median row offset: undistorted %.3f px (%d inliers), ideal %.3f px, lens "
      "ignored %.3f px\n",
      undistorted.matches.median_row_offset_px, undistorted.matches.inliers,
      ideal.matches.median_row_offset_px, ignored.matches.median_row_offset_px);
  EXPECT_LT(undistorted.matches.median_row_offset_px, 0.5);
  EXPECT_GT(ignored.matches.median_row_offset_px, 0.5);
  EXPECT_GT(undistorted.matches.inliers, 100);
  // Nothing had to be rectified: the undistorted pair is the ideal rectified pair.
  for (const std::string& note : undistorted.notes)
    EXPECT_EQ(note.find("rectified"), std::string::npos) << note;
  std::vector<double> rows;
  for (const SparseCorrespondence& c : undistorted.matches.inlier_pairs)
    rows.push_back(std::abs(double(c.y) - double(c.other_y)));
  std::sort(rows.begin(), rows.end());
  EXPECT_LT(rows[rows.size() * 9 / 10], 1.0);  // 90% within a pixel

  // A given δ follows by its nearest sample: the ideal map again, but for the odd edge.
  ASSERT_TRUE(a.known_delta.has_value());
  std::vector<double> error;
  for (int y = 8; y < kHeight - 8; ++y)
    for (int x = 8; x < kWidth - 8; ++x)
      error.push_back(std::abs(a.known_delta->at(x, y) - left.ideal_delta.at(x, y)));
  EXPECT_LT(median(error),
            1e-3 * median(std::vector<double>(left.ideal_delta.data(),
                                              left.ideal_delta.data() + left.ideal_delta.size())));
}

TEST(Undistortion, ACameraWithoutALensIsLeftAsItIs) {
  const Mat3 K = intrinsics(64, 48);
  const RigCamera pinhole{"p", View::from_krc(K, Mat3::identity(), {0, 0, 0}, 64, 48).value(), K,
                          Mat3::identity()};
  const Undistorter u = Undistorter::make(pinhole).value();
  Image image(64, 48, 3, 7);
  const ViewInput out = u.apply(ViewInput{pinhole, image, {}}).value();
  EXPECT_EQ(out.texture.at(10, 10, 0), 7);
  EXPECT_EQ(u.apply(ViewInput{pinhole, Image(32, 48, 3), {}}).status().code(),
            ErrorCode::kSizeMismatch);
  // A lens that folds within the image is refused here too (a RigCamera built in code).
  RigCamera folding = pinhole;
  folding.distortion = LensDistortion{-50, 0, 0, 0, 0, false};
  EXPECT_EQ(Undistorter::make(folding).status().code(), ErrorCode::kInvalidArgument);
}

// EuRoC V1_01 (../shared/data/euroc_v1_01, not in the repository): undistorted and rectified
// with its calibration, the inliers' rows agree to about 0.14 px (its README, with OpenCV's
// stereoRectify).
TEST(Undistortion, EurocRowsLineUpAfterUndistortionAndRectification) {
  const std::filesystem::path data =
      std::filesystem::path(__FILE__).parent_path() / "../../../shared/data/euroc_v1_01";
  if (!std::filesystem::exists(data / "rig.json")) GTEST_SKIP() << data << " is absent";
  const std::vector<RigCamera> rig = read_rig_file((data / "rig.json").string()).value();
  ASSERT_TRUE(rig[0].distortion && rig[1].distortion);
  const Undistorter ul = Undistorter::make(rig[0]).value();
  const Undistorter ur = Undistorter::make(rig[1]).value();
  std::vector<double> offsets;
  for (const char* frame : {"000000.png", "000094.png"}) {
    const ViewInput a =
        ul.apply({rig[0], read_image((data / "left" / frame).string()).value(), {}}).value();
    const ViewInput b =
        ur.apply({rig[1], read_image((data / "right" / frame).string()).value(), {}}).value();
    EncodeDiagnostics diagnostics;
    const auto views = encode_frame(a, b, EncoderOptions{}, &diagnostics);
    ASSERT_TRUE(views.ok()) << views.status().to_string();
    const auto rectification =
        encoder_internal::rectify_calibrated(a.camera.view, b.camera.view).value();
    std::vector<encoder_internal::PointPair> pairs;
    for (const SparseCorrespondence& c : diagnostics.matches.inlier_pairs)
      pairs.push_back({c.x, c.y, c.other_x, c.other_y});
    std::vector<double> frame_offsets;
    for (const auto& p : encoder_internal::to_rectified(pairs, rectification))
      frame_offsets.push_back(std::abs(double(p.left_y) - double(p.right_y)));
    std::printf(
        "euroc %s: %d inliers, rows after rectification differ by a median %.3f px "
        "(before: %.2f px)\n",
        frame, diagnostics.matches.inliers, median(frame_offsets),
        diagnostics.matches.median_row_offset_px);
    offsets.insert(offsets.end(), frame_offsets.begin(), frame_offsets.end());
  }
  EXPECT_LT(median(offsets), 0.3);
}

}  // namespace
}  // namespace stereocast
