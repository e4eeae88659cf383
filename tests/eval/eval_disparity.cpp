// Disparity quality on real photographs: stereocast's encoder side by side with OpenCV's
// StereoSGBM on the Middlebury 2003 Cones and Teddy pairs (im2 + im6, quarter size), for
// both views. bad-T is the percentage of pixels with known ground truth (> 0) whose
// disparity is off by more than T px; a pixel a method leaves invalid counts as wrong.
//
//   stereocast-eval-disparity DATA_DIR [--require-better] [--preset best|balanced|live]
//                             [--features sift|orb|akaze]
//
// DATA_DIR holds middlebury2003/{cones,teddy}/{im2.png,im6.png,disp2.pgm,disp6.pgm}
// (ground truth: grey / 4 px, 0 unknown). With --require-better the exit status is 1 unless
// stereocast beats SGBM in both measures on every view.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stereocast/encoder.h"
#include "stereocast/image_io.h"

namespace {

using stereocast::Image;
using stereocast::Plane;

struct Errors {
  double bad1 = 0, bad2 = 0;
};

// `disparity` NaN = invalid; truth in px, 0 = unknown.
Errors errors_against(const Plane<float>& disparity, const Plane<float>& truth) {
  long known = 0, bad1 = 0, bad2 = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const float t = truth.data()[i];
    if (!(t > 0)) continue;
    ++known;
    const float d = disparity.data()[i];
    const float error = std::isnan(d) ? INFINITY : std::abs(d - t);
    bad1 += error > 1.0f;
    bad2 += error > 2.0f;
  }
  return {100.0 * double(bad1) / double(known), 100.0 * double(bad2) / double(known)};
}

cv::Mat as_mat(const Image& image) {
  return cv::Mat(image.height(), image.width(), CV_8UC3, const_cast<std::uint8_t*>(image.data()));
}

// SGBM with the parameters; the right view's map comes from the mirrored pair.
Plane<float> sgbm_disparity(const Image& left, const Image& right, bool for_right_view) {
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(0, 64, 5, 8 * 3 * 25, 32 * 3 * 25, 0, 0, 10,
                                                        100, 2, cv::StereoSGBM::MODE_HH);
  cv::Mat a = as_mat(left), b = as_mat(right), raw;
  if (for_right_view) {
    cv::Mat fa, fb;
    cv::flip(b, fa, 1);
    cv::flip(a, fb, 1);
    sgbm->compute(fa, fb, raw);
    cv::flip(raw, raw, 1);
  } else {
    sgbm->compute(a, b, raw);
  }
  Plane<float> out(left.width(), left.height());
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x) {
      const short v = raw.at<short>(y, x);
      out.at(x, y) = v < 0 ? NAN : static_cast<float>(v) / 16.0f;
    }
  return out;
}

// Classic disparity from δ for the default unit-baseline cameras: D = δ·b/|U| = δ·width.
Plane<float> disparity_from_delta(const stereocast::ReferenceView& view) {
  Plane<float> out(view.delta.width(), view.delta.height());
  const double per_delta = 1.0 / norm(view.view.U());
  for (std::size_t i = 0; i < out.size(); ++i)
    out.data()[i] = static_cast<float>(view.delta.data()[i] * per_delta);
  return out;
}

Plane<float> ground_truth(const std::string& path) {
  Plane<float> raw = stereocast::read_scalar_map(path).value();
  for (std::size_t i = 0; i < raw.size(); ++i) raw.data()[i] /= 4.0f;
  return raw;
}

struct Row {
  std::string name;
  Errors ours, sgbm;
};

bool evaluate_scene(const std::filesystem::path& dir, const std::string& scene,
                    const stereocast::EncoderOptions& options, std::vector<Row>& rows,
                    double& seconds) {
  const auto left_r = stereocast::read_image((dir / "im2.png").string());
  const auto right_r = stereocast::read_image((dir / "im6.png").string());
  if (!left_r.ok() || !right_r.ok()) {
    std::fprintf(stderr, "%s: %s\n", scene.c_str(),
                 (!left_r.ok() ? left_r.status() : right_r.status()).to_string().c_str());
    return false;
  }
  const Image& left = *left_r;
  const Image& right = *right_r;
  stereocast::ViewInput l{stereocast::default_left_camera(left.width(), left.height()), left, {}};
  stereocast::ViewInput r{
      stereocast::default_right_camera(right.width(), right.height()), right, {}};
  const auto start = std::chrono::steady_clock::now();
  stereocast::EncodeDiagnostics diagnostics;
  auto views = stereocast::encode_frame(l, r, options, &diagnostics);
  seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!views.ok()) {
    std::fprintf(stderr, "%s: %s\n", scene.c_str(), views.status().to_string().c_str());
    return false;
  }
  std::fprintf(stderr, "%s: %d inliers, disparity range [%g, %g]\n", scene.c_str(),
               diagnostics.matches.inliers, diagnostics.matches.disparity_min,
               diagnostics.matches.disparity_max);
  for (int view = 0; view < 2; ++view) {
    const Plane<float> truth =
        ground_truth((dir / (view == 0 ? "disp2.pgm" : "disp6.pgm")).string());
    rows.push_back({scene + (view == 0 ? " im2" : " im6"),
                    errors_against(disparity_from_delta((*views)[view]), truth),
                    errors_against(sgbm_disparity(left, right, view == 1), truth)});
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DATA_DIR [--require-better]\n", argv[0]);
    return 2;
  }
  const std::filesystem::path root = std::filesystem::path(argv[1]) / "middlebury2003";
  bool require_better = false;
  stereocast::EncoderOptions options;
  std::string preset = "best";
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--require-better") {
      require_better = true;
    } else if (a == "--preset" && i + 1 < argc) {
      preset = argv[++i];
      const std::optional<stereocast::EncoderPreset> p = stereocast::parse_encoder_preset(preset);
      if (!p) return std::fprintf(stderr, "unknown preset %s\n", preset.c_str()), 2;
      options.preset = *p;
    } else if (a == "--features" && i + 1 < argc) {
      options.features = stereocast::parse_feature_kind(argv[++i]);
      if (!options.features) return std::fprintf(stderr, "unknown features %s\n", argv[i]), 2;
    } else {
      return std::fprintf(stderr, "unexpected argument %s\n", a.c_str()), 2;
    }
  }
  std::printf("preset %s\n", preset.c_str());
  if (!std::filesystem::is_directory(root)) {
    std::printf("eval-disparity: %s not found, skipped\n", root.string().c_str());
    return 0;
  }
  std::vector<Row> rows;
  double seconds = 0;
  for (const char* scene : {"cones", "teddy"})
    if (!evaluate_scene(root / scene, scene, options, rows, seconds)) return 1;
  std::printf("%-10s | %-21s | %-21s\n", "view", "stereocast bad-1 bad-2",
              "SGBM       bad-1 bad-2");
  bool better = true;
  for (const Row& row : rows) {
    std::printf("%-10s | %10.2f%% %8.2f%% | %10.2f%% %8.2f%%\n", row.name.c_str(), row.ours.bad1,
                row.ours.bad2, row.sgbm.bad1, row.sgbm.bad2);
    better &= row.ours.bad1 < row.sgbm.bad1 && row.ours.bad2 < row.sgbm.bad2;
  }
  std::printf("stereocast encode time: %.3f s for both pairs; better than SGBM everywhere: %s\n",
              seconds, better ? "yes" : "no");
  return (require_better && !better) ? 1 : 0;
}
