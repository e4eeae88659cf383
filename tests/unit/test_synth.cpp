// The synthetic renderer is the ground truth of every other test: its δ must be exact, its
// colours view-independent, its visibility masks right, and its textures detailed but free
// of aliasing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "../support/shape_distance.h"
#include "stereocast/synth.h"

namespace stereocast::synth {
namespace {

constexpr int kWidth = 480, kHeight = 360;

View pinhole(int width, int height, double focal, const Vec3& C) {
  return View::pinhole(width, height, focal, C).value();
}

Scene scene_of(std::vector<Shape> shapes) {
  Scene scene;
  scene.name = "test";
  std::uint64_t seed = 7;
  for (Shape& shape : shapes) {
    TextureSpec spec;
    spec.seed = seed++;
    scene.surfaces.push_back({std::move(shape), make_texture(spec)});
  }
  return scene;
}

Rectangle wall_at(double z, double half_size = 100) {
  return make_rectangle({0, 0, z}, Mat3::identity(), half_size, half_size);
}

using ::stereocast::testing::distance_to_surface;

double luminance(const Image& image, int x, int y) {
  return 0.299 * image.at(x, y, 0) + 0.587 * image.at(x, y, 1) + 0.114 * image.at(x, y, 2);
}

double bilinear(const Image& image, double x, double y, int channel) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  const auto at = [&](int dx, int dy) { return double(image.at(x0 + dx, y0 + dy, channel)); };
  return (1 - fy) * ((1 - fx) * at(0, 0) + fx * at(1, 0)) +
         fy * ((1 - fx) * at(0, 1) + fx * at(1, 1));
}

double percentile(std::vector<double> values, double fraction) {
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(fraction * double(values.size() - 1))];
}

// ---- Exact generalized disparity ---------------------------------------------------------

TEST(SynthDelta, FrontoParallelPlaneHasDeltaOfInverseDepth) {
  const Scene scene = scene_of({wall_at(5.0)});
  for (const Vec3 C : {Vec3{0, 0, 0}, Vec3{0.3, -0.2, 1.0}}) {
    const Rendering r = render(scene, pinhole(64, 48, 64, C));
    const float expected = static_cast<float>(1.0 / (5.0 - C.z));
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) ASSERT_FLOAT_EQ(r.delta.at(x, y), expected) << x << "," << y;
  }
}

TEST(SynthDelta, RotatedCameraSeesItsFrontoParallelPlaneAtInverseDepth) {
  // R maps world to camera, so the camera's axes in the world are the columns of Rᵀ.
  const Mat3 R = rotation({0.3, 1, 0.2}, 0.6);
  const Vec3 C{1, 2, -3};
  const Mat3 K = Mat3::from_rows({80, 0, 31.5}, {0, 80, 23.5}, {0, 0, 1});
  const View view = View::from_krc(K, R, C, 64, 48).value();
  const Scene scene =
      scene_of({make_rectangle(C + 4.0 * R.transposed().col(2), R.transposed(), 100, 100)});
  const Rendering r = render(scene, view);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) ASSERT_NEAR(r.delta.at(x, y), 0.25f, 1e-6) << x << "," << y;
}

TEST(SynthDelta, ScalingPScalesDelta) {
  const Scene scene = make_scene("boxes").value();
  const View view = pinhole(96, 72, 96, {0.1, 0, 0});
  const View doubled = View::from_p(view.C(), view.P() * 2.0, 96, 72).value();
  const Rendering a = render(scene, view), b = render(scene, doubled);
  EXPECT_EQ(a.colour, b.colour);
  for (int y = 0; y < 72; ++y)
    for (int x = 0; x < 96; ++x) ASSERT_FLOAT_EQ(b.delta.at(x, y), 2 * a.delta.at(x, y));
}

TEST(SynthDelta, PointsRebuiltFromDeltaLieOnTheSurfaceSeen) {
  for (const std::string& name : scene_names()) {
    const Scene scene = make_scene(name).value();
    const Rig rig = default_rig(scene, kWidth, kHeight);
    for (const View* view : {&rig.left, &rig.right}) {
      const Rendering r = render(scene, *view);
      double worst = 0;
      for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
          const Vec3 X = view->point_at(x, y, r.delta.at(x, y));
          const Shape& shape = scene.surfaces[r.surface.at(x, y)].shape;
          worst = std::max(worst, distance_to_surface(shape, X) / norm(X - view->C()));
        }
      }
      // δ is a float: 2⁻²⁴ relative error in δ moves X by that fraction of its range.
      EXPECT_LT(worst, 4e-7) << name;
    }
  }
}

TEST(SynthIntersect, AnalyticHits) {
  const Scene sphere = scene_of({Sphere{{0, 0, 5}, 1}});
  std::optional<Hit> hit = intersect(sphere, {0, 0, 0}, {0, 0, 2});
  ASSERT_TRUE(hit);
  EXPECT_DOUBLE_EQ(hit->t, 2.0);  // t is in units of dir: z = 4
  EXPECT_NEAR(norm(hit->normal - Vec3{0, 0, -1}), 0, 1e-12);
  EXPECT_FALSE(intersect(sphere, {0, 0, 0}, {0, 0, 1}, 3.9));  // t_max is exclusive of hits
  EXPECT_FALSE(intersect(sphere, {0, 1.01, 0}, {0, 0, 1}));

  // A cube turned 45° about y shows its edge: the ray along z meets it at z = 5 − √2.
  const Scene cube =
      scene_of({Box{{0, 0, 5}, rotation({0, 1, 0}, std::numbers::pi / 4), {1, 1, 1}}});
  hit = intersect(cube, {0, 0, 0}, {0, 0, 1});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 5 - std::sqrt(2.0), 1e-12);
  hit = intersect(cube, {0, 0, 5}, {1, 0, 0});  // from inside: the far side, at x = √2
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, std::sqrt(2.0), 1e-12);

  const Scene card = scene_of({make_rectangle({0, 0, 3}, rotation({1, 0, 0}, 0.5), 1, 1)});
  EXPECT_TRUE(intersect(card, {0, 0, 0}, {0, 0, 1}));
  EXPECT_FALSE(intersect(card, {0, 0, 0}, {0.5, 0, 1}));  // passes beside it (x = 1.5)
  EXPECT_FALSE(intersect(card, {0, 0, 0}, {0, 0, -1}));   // behind the origin
}

TEST(SynthRender, RaysThatMissEverythingSeeSkyAtZeroDelta) {
  const Scene scene = make_scene("boxes").value();
  // Looking back along −z: the scene is behind this camera.
  const Mat3 K = Mat3::from_rows({96, 0, 47.5}, {0, 96, 35.5}, {0, 0, 1});
  const View backward =
      View::from_krc(K, rotation({0, 1, 0}, std::numbers::pi), {0, 0, 0}, 96, 72).value();
  const Rendering r = render(scene, backward);
  const auto sky_byte = [](double v) { return static_cast<std::uint8_t>(v * 255 + 0.5); };
  for (int y = 0; y < 72; ++y) {
    for (int x = 0; x < 96; ++x) {
      ASSERT_EQ(r.delta.at(x, y), 0.0f);
      ASSERT_EQ(r.surface.at(x, y), -1);
      ASSERT_EQ(r.colour.at(x, y, 0), sky_byte(scene.sky.r));
      ASSERT_EQ(r.colour.at(x, y, 2), sky_byte(scene.sky.b));
    }
  }
  // Points at infinity: seen by a view looking the same way, not by one looking away.
  const Mask same = visible_from(scene, backward, backward);
  EXPECT_EQ(std::count(same.data(), same.data() + same.size(), 1), 96 * 72);
  const Mask forward = visible_from(scene, backward, pinhole(96, 72, 96, {0, 0, 0}));
  EXPECT_EQ(std::count(forward.data(), forward.data() + forward.size(), 1), 0);
}

TEST(SynthRender, IsDeterministic) {
  const Scene a = make_scene("occluders").value(), b = make_scene("occluders").value();
  const View view = pinhole(160, 120, 160, {0.2, 0.1, 0});
  const Rendering ra = render(a, view), rb = render(b, view);
  EXPECT_EQ(ra.colour, rb.colour);
  EXPECT_EQ(ra.delta, rb.delta);
  EXPECT_EQ(ra.surface, rb.surface);
}

// ---- Scenes and rig ----------------------------------------------------------------------

TEST(SynthScenes, UnknownNameFailsAndListsTheValidOnes) {
  const Result<Scene> scene = make_scene("teapot");
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.status().code(), ErrorCode::kInvalidArgument);
  EXPECT_NE(scene.status().message().find("teapot"), std::string::npos);
  for (const std::string& name : scene_names())
    EXPECT_NE(scene.status().message().find(name), std::string::npos) << name;
}

TEST(SynthScenes, FillTheDefaultRigWithDepthAndHyperStereoDisparity) {
  ASSERT_GE(scene_names().size(), 3u);
  for (const std::string& name : scene_names()) {
    const Scene scene = make_scene(name).value();
    EXPECT_EQ(scene.name, name);
    const Rig rig = default_rig(scene, kWidth, kHeight);
    EXPECT_EQ(rig.left.C(), (Vec3{0, 0, 0}));
    EXPECT_EQ(rig.right.C(), (Vec3{scene.baseline, 0, 0}));
    for (const View* view : {&rig.left, &rig.right}) {
      const Rendering r = render(scene, *view);
      const auto [lo, hi] = std::minmax_element(r.delta.data(), r.delta.data() + r.delta.size());
      ASSERT_GT(*lo, 0.0f) << name << ": the background must fill the view";
      // Depth between 3 and 13 units, a range of at least 3:1.
      EXPECT_GT(1 / *hi, 3.0) << name;
      EXPECT_LT(1 / *lo, 13.0) << name;
      EXPECT_GT(*hi / *lo, 3.0) << name;
      // Classic disparity D = f·b·δ with f = width.
      EXPECT_LT(kWidth * scene.baseline * *hi, 160.0) << name;
      EXPECT_GT(kWidth * scene.baseline * *lo, 30.0) << name;
    }
  }
}

TEST(SynthScenes, RigViewsSeeTheSameColourAtTheSamePoint) {
  for (const std::string& name : scene_names()) {
    const Scene scene = make_scene(name).value();
    const Rig rig = default_rig(scene, kWidth, kHeight);
    const Rendering left = render(scene, rig.left), right = render(scene, rig.right);
    const Mask left_ok = resolved_pixels(scene, rig.left, left);
    const Mask right_ok = resolved_pixels(scene, rig.right, right);
    const Mask seen = visible_from(scene, rig.left, rig.right);
    std::vector<double> errors, shifted_errors;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        if (!left_ok.at(x, y) || !seen.at(x, y)) continue;
        const View::Projection p = rig.right.project(rig.left.point_at(x, y, left.delta.at(x, y)));
        const int px = static_cast<int>(std::floor(p.x)), py = static_cast<int>(std::floor(p.y));
        // Interpolate only inside one resolved surface of the right view.
        if (px < 2 || py < 0 || px + 1 >= kWidth || py + 1 >= kHeight) continue;
        if (!right_ok.at(px, py) || !right_ok.at(px + 1, py) || !right_ok.at(px, py + 1) ||
            !right_ok.at(px + 1, py + 1) || !right_ok.at(px - 2, py))
          continue;
        for (int c = 0; c < 3; ++c) {
          errors.push_back(std::abs(bilinear(right.colour, p.x, p.y, c) - left.colour.at(x, y, c)));
          shifted_errors.push_back(
              std::abs(bilinear(right.colour, p.x - 2, p.y, c) - left.colour.at(x, y, c)));
        }
      }
    }
    ASSERT_GT(errors.size(), 3u * kWidth * kHeight / 2) << name;
    // Bilinear interpolation of periods >= 4 px costs about a level (8-bit rounding
    // included); sampling 2 px off costs several times more.
    const double median = percentile(errors, 0.5), p99 = percentile(errors, 0.99);
    EXPECT_LT(median, 1.0) << name;
    EXPECT_LT(p99, 4.0) << name;
    EXPECT_GT(percentile(shifted_errors, 0.5), std::max(2.0, 3 * median)) << name;
  }
}

// ---- Visibility --------------------------------------------------------------------------

TEST(SynthVisibility, AViewSeesAllItSees) {
  for (const std::string& name : scene_names()) {
    const Scene scene = make_scene(name).value();
    const Rig rig = default_rig(scene, kWidth, kHeight);
    const Mask mask = visible_from(scene, rig.left, rig.left);
    EXPECT_EQ(std::count(mask.data(), mask.data() + mask.size(), 1), kWidth * kHeight) << name;
  }
}

TEST(SynthVisibility, MarksTheShadowOfAKnownOccluder) {
  // A wall at z = 10 behind a square occluder |x|, |y| <= 0.5 at z = 4. The right camera,
  // 0.4 to the right, cannot see the wall for x in [−1.85, −1.25], |y| <= 1.25, which the
  // left one sees at columns 150.7..179.5 and rows 119.5..239.5; nor the wall left of
  // x = −4.6 (outside its image), the left view's columns 0..18.7.
  const Scene scene =
      scene_of({wall_at(10.0), make_rectangle({0, 0, 4}, Mat3::identity(), 0.5, 0.5)});
  const View left = pinhole(kWidth, kHeight, kWidth, {0, 0, 0});
  const View right = pinhole(kWidth, kHeight, kWidth, {0.4, 0, 0});
  const Mask mask = visible_from(scene, left, right);
  const auto count_in = [&](int x0, int x1, int y0, int y1, int value) {
    int n = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) n += mask.at(x, y) == value;
    return n;
  };
  EXPECT_EQ(count_in(152, 178, 121, 238, 0), 27 * 118);         // the shadow
  EXPECT_EQ(count_in(0, 17, 0, kHeight - 1, 0), 18 * kHeight);  // outside right's image
  EXPECT_EQ(count_in(181, 298, 121, 238, 1), 118 * 118);        // the occluder itself
  EXPECT_EQ(count_in(301, kWidth - 1, 0, kHeight - 1, 1), (kWidth - 301) * kHeight);
  EXPECT_EQ(count_in(20, 149, 0, kHeight - 1, 1), 130 * kHeight);
  // Nothing else is hidden: the total is the two areas, to within their boundary pixels.
  const int hidden = count_in(0, kWidth - 1, 0, kHeight - 1, 0);
  EXPECT_NEAR(hidden, 19 * kHeight + 29 * 120, 2 * (kHeight + 29 + 120));
}

// ---- Textures ----------------------------------------------------------------------------

TEST(SynthTexture, IsReproducibleAndWithinItsBand) {
  TextureSpec spec;
  spec.seed = 42;
  spec.shortest_wavelength = 0.3;
  spec.longest_wavelength = 3.0;
  spec.stretch = {1, 1, 2};
  const SolidTexture a = make_texture(spec), b = make_texture(spec);
  ASSERT_EQ(a.waves.size(), static_cast<std::size_t>(spec.wave_count));
  for (std::size_t i = 0; i < a.waves.size(); ++i) {
    EXPECT_EQ(a.waves[i].frequency, b.waves[i].frequency);
    EXPECT_EQ(a.waves[i].phase, b.waves[i].phase);
    EXPECT_LE(norm(a.waves[i].frequency), 1 / 0.3 + 1e-12);
    EXPECT_GE(norm(a.waves[i].frequency), 1 / (3.0 * 2) - 1e-12);
  }
  spec.seed = 43;
  EXPECT_NE(make_texture(spec).waves[0].frequency, a.waves[0].frequency);

  // The per-channel spread about the base is the requested contrast.
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Vec3 X{0.37 * i, std::sin(0.11 * i) * 40, std::cos(0.07 * i) * 40};
    const double g = evaluate(a, X).g - a.base.g;
    sum += g, sum2 += g * g;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), spec.contrast, 0.3 * spec.contrast);
}

TEST(SynthTexture, RenderingsHaveLocalDetail) {
  for (const std::string& name : scene_names()) {
    const Scene scene = make_scene(name).value();
    const View view = default_rig(scene, kWidth, kHeight).left;
    const Rendering r = render(scene, view);
    const Mask ok = resolved_pixels(scene, view, r);
    std::vector<double> deviations;  // luminance spread in 5x5 windows on one surface
    for (int y = 2; y + 2 < kHeight; y += 5) {
      for (int x = 2; x + 2 < kWidth; x += 5) {
        double sum = 0, sum2 = 0;
        bool inside = true;
        for (int dy = -2; dy <= 2; ++dy) {
          for (int dx = -2; dx <= 2; ++dx) {
            inside = inside && ok.at(x + dx, y + dy);
            const double v = luminance(r.colour, x + dx, y + dy);
            sum += v, sum2 += v * v;
          }
        }
        if (inside) deviations.push_back(std::sqrt(std::max(0.0, sum2 / 25 - sum * sum / 625)));
      }
    }
    ASSERT_GT(deviations.size(), 1000u) << name;
    EXPECT_GT(percentile(deviations, 0.05), 0.5) << name << ": flat patches";
    EXPECT_GT(percentile(deviations, 0.5), 3.0) << name << ": too little detail";
  }
}

// Fraction of the (non-DC) energy of `samples` above `cutoff` cycles per pixel, Hann-windowed.
double high_band_fraction(const std::vector<double>& samples, double cutoff) {
  const std::size_t n = samples.size();
  double mean = 0;
  for (double v : samples) mean += v / double(n);
  double high = 0, total = 0;
  for (std::size_t k = 1; k <= n / 2; ++k) {
    std::complex<double> sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double window = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * double(i) / double(n));
      sum += window * (samples[i] - mean) *
             std::polar(1.0, -2 * std::numbers::pi * double(k * i) / double(n));
    }
    const double energy = std::norm(sum);
    total += energy;
    if (double(k) / double(n) > cutoff) high += energy;
  }
  return total > 0 ? high / total : 0;
}

TEST(SynthTexture, RenderingsAreBandLimited) {
  constexpr int kRun = 32;
  for (const std::string& name : scene_names()) {
    const Scene scene = make_scene(name).value();
    const Rig rig = default_rig(scene, kWidth, kHeight);
    for (const View* view : {&rig.left, &rig.right}) {
      const Rendering r = render(scene, *view);
      const Mask ok = resolved_pixels(scene, *view, r);
      EXPECT_GT(std::count(ok.data(), ok.data() + ok.size(), 1), 0.85 * kWidth * kHeight)
          << name << ": most of the image must be resolved";
      // Spectra of runs of pixels on one surface (silhouettes and grazing faces included),
      // along rows and along columns: almost no energy above 0.35 cycles/px (an aliased
      // texture puts several percent there).
      double high = 0;
      int runs = 0;
      for (const bool along_rows : {true, false}) {
        const int lines = along_rows ? kHeight : kWidth, length = along_rows ? kWidth : kHeight;
        for (int line = 0; line < lines; line += 7) {
          for (int start = 0; start + kRun <= length; start += kRun) {
            std::vector<double> run;
            for (int i = start; i < start + kRun; ++i) {
              const int x = along_rows ? i : line, y = along_rows ? line : i;
              if (r.surface.at(x, y) !=
                  r.surface.at(along_rows ? start : x, along_rows ? y : start))
                break;
              run.push_back(luminance(r.colour, x, y));
            }
            if (run.size() < kRun) continue;
            high += high_band_fraction(run, 0.35), ++runs;
          }
        }
      }
      ASSERT_GT(runs, 200) << name;
      EXPECT_LT(high / runs, 0.01) << name;
    }
  }
}

}  // namespace
}  // namespace stereocast::synth
