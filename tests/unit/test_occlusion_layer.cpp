// The encoder's occlusion layer (add_occlusion_layers) on synthetic scenes with exact δ: the
// background rendered alone is the truth the layer is checked against (never its input).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "stereocast/occlusion_layer.h"
#include "stereocast/synth.h"
#include "stereocast/synth_sequence.h"

namespace stereocast {
namespace {

constexpr double kWallZ = 9.3;  // warps by a non-integer shift: splats really resample

synth::Surface wall(const synth::SolidTexture& texture) {
  return {synth::make_rectangle({0.5, 0.0, kWallZ}, Mat3::identity(), 14.0, 10.0), texture};
}

// A textured wall with smooth texture (periods of 20 px and more at 450 px width).
synth::SolidTexture smooth_texture() {
  synth::TextureSpec spec;
  spec.seed = 7;
  spec.base = {0.55, 0.5, 0.4};
  spec.shortest_wavelength = 0.45;
  spec.longest_wavelength = 4.0;
  spec.contrast = 0.15;
  return synth::make_texture(spec);
}

// Diagonal stripes of 12 px period on the wall at 450 px width, strong contrast.
synth::SolidTexture stripes() {
  const double wavelength = 12.0 * kWallZ / 450.0;
  const double c = std::cos(20 * std::numbers::pi / 180), s = std::sin(20 * std::numbers::pi / 180);
  return {{0.5, 0.5, 0.5}, {{Vec3{c, s, 0} / wavelength, 0.3, {0.3, 0.3, 0.3}}}};
}

synth::Surface box() {
  synth::TextureSpec spec;
  spec.seed = 3;
  spec.base = {0.8, 0.3, 0.25};
  return {synth::axis_aligned_box({-0.6, -0.8, 4.0}, {0.6, 0.8, 5.0}), synth::make_texture(spec)};
}

synth::Scene scene_of(std::vector<synth::Surface> surfaces) {
  synth::Scene scene;
  scene.name = "occlusion_layer_test";
  scene.surfaces = std::move(surfaces);
  return scene;
}

ReferenceView reference(const synth::Scene& scene, const View& view, const char* name) {
  synth::Rendering r = synth::render(scene, view);
  return {name, view, std::move(r.colour), std::move(r.delta), {}, std::nullopt};
}

AccessUnit pair_unit(const synth::Scene& scene, int width, int height) {
  const synth::Rig rig = synth::default_rig(scene, width, height);
  AccessUnit unit;
  unit.views.push_back(reference(scene, rig.left, "left"));
  unit.views.push_back(reference(scene, rig.right, "right"));
  return unit;
}

int layer_samples(const ReferenceView& v) {
  if (!v.occlusion) return 0;
  return static_cast<int>(std::count_if(v.occlusion->delta.data(),
                                        v.occlusion->delta.data() + v.occlusion->delta.size(),
                                        [](float d) { return !std::isnan(d); }));
}

double grey(const Image& image, int x, int y) {
  return (image.at(x, y, 0) + image.at(x, y, 1) + image.at(x, y, 2)) / 3.0;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= double(a.size()), mb /= double(a.size());
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma),
        sbb += (b[i] - mb) * (b[i] - mb);
  return sab / std::sqrt(saa * sbb + 1e-12);
}

// The truth behind a pixel: the hidden surface's δ and colour, for the pixels where the other
// reference saw it.
struct HiddenTruth {
  DeltaMap delta;  // NaN where the pixel sees nothing hidden, or where it is unchecked
  Image colour;
};

// Whether `other` sees the point X (its rendering there is X itself, within 1% in δ).
bool sees(const ReferenceView& other, const Vec3& X) {
  const View::Projection p = other.view.project(X);
  const int u = int(std::lround(p.x)), v = int(std::lround(p.y));
  return p.in_front && other.delta.contains(u, v) &&
         std::abs(other.delta.at(u, v) - p.delta) <= 0.01 * p.delta;
}

// Keeps the truth only where `other` sees the hidden point of the pixel and of its 8
// neighbours, so that splat rounding at the visibility boundary is not counted.
void keep_seen(HiddenTruth& truth, const View& self, const ReferenceView& other) {
  const int w = truth.delta.width(), h = truth.delta.height();
  Mask seen(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float d = truth.delta.at(x, y);
      seen.at(x, y) = d > 0 && sees(other, self.point_at(x, y, d));
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bool all = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          all = all && seen.contains(x + dx, y + dy) && seen.at(x + dx, y + dy);
      if (!all) truth.delta.at(x, y) = kUnknownDelta;
    }
}

struct LayerAgreement {
  int checked = 0, covered = 0, delta_off = 0;
  double mean_grey_error = 0, p95_grey_error = 0;
};

LayerAgreement compare(const OcclusionLayer& layer, const HiddenTruth& truth) {
  LayerAgreement a;
  std::vector<double> errors;
  for (int y = 0; y < truth.delta.height(); ++y)
    for (int x = 0; x < truth.delta.width(); ++x) {
      const float t = truth.delta.at(x, y);
      if (std::isnan(t)) continue;
      ++a.checked;
      const float d = layer.delta.at(x, y);
      if (std::isnan(d)) continue;
      ++a.covered;
      if (std::abs(d - t) > 0.005f * t) ++a.delta_off;
      errors.push_back(std::abs(grey(layer.colour, x, y) - grey(truth.colour, x, y)));
    }
  if (errors.empty()) return a;
  std::sort(errors.begin(), errors.end());
  for (double e : errors) a.mean_grey_error += e / double(errors.size());
  a.p95_grey_error = errors[errors.size() * 95 / 100];
  return a;
}

// A board facing the cameras (no sides of its own to hide) in front of a textured wall: the
// layer of the left view behind the board's right edge is the wall, as the right view saw it.
// Nearly every checked pixel is in the layer, with the true δ (all but `delta_off_share` of
// them) and the true colour within a few grey levels.
void expect_agreement(const char* what, const LayerAgreement& a, double delta_off_share) {
  std::printf("%s: %d checked, %d covered, %d δ off, grey error mean %.2f p95 %.1f\n", what,
              a.checked, a.covered, a.delta_off, a.mean_grey_error, a.p95_grey_error);
  ASSERT_GT(a.checked, 5000) << what;
  EXPECT_GE(a.covered, 0.99 * a.checked) << what;
  EXPECT_LE(a.delta_off, delta_off_share * a.covered) << what;
  EXPECT_LE(a.mean_grey_error, 3.0) << what;
  EXPECT_LE(a.p95_grey_error, 8.0) << what;
}

TEST(OcclusionLayer, BackgroundSeenByTheOtherViewMatchesTheTruth) {
  const synth::Surface board{synth::make_rectangle({0, 0, 4.0}, Mat3::identity(), 0.6, 0.8),
                             box().texture};
  const synth::Scene scene = scene_of({wall(smooth_texture()), board});
  AccessUnit unit = pair_unit(scene, 450, 375);
  ASSERT_TRUE(add_occlusion_layers(unit).ok());
  ASSERT_TRUE(unit.views[0].occlusion.has_value());
  const View& left = unit.views[0].view;
  // The truth: the wall rendered alone, behind the board's pixels.
  synth::Rendering alone = synth::render(scene_of({wall(smooth_texture())}), left);
  HiddenTruth truth{std::move(alone.delta), std::move(alone.colour)};
  for (int y = 0; y < 375; ++y)
    for (int x = 0; x < 450; ++x)
      if (std::abs(unit.views[0].delta.at(x, y) - 0.25f) > 1e-3f)
        truth.delta.at(x, y) = kUnknownDelta;
  keep_seen(truth, left, unit.views[1]);

  // The right view sees 64 px behind the board's right edge; the no-zone reach (eyes out to
  // a baseline past each reference) asks for more, so all of them are in the layer.
  expect_agreement("board", compare(*unit.views[0].occlusion, truth), 0.0);
}

// Behind a box's front face the nearest hidden surface is, near its right edge, the box's own
// side (from inside), then the wall: the layer holds the nearest one the right view saw.
TEST(OcclusionLayer, HoldsTheNearestHiddenSurfaceTheOtherViewSaw) {
  const synth::Scene scene = scene_of({wall(smooth_texture()), box()});
  AccessUnit unit = pair_unit(scene, 450, 375);
  ASSERT_TRUE(add_occlusion_layers(unit).ok());
  ASSERT_TRUE(unit.views[0].occlusion.has_value());
  const View& left = unit.views[0].view;
  HiddenTruth truth{DeltaMap(450, 375, 1, kUnknownDelta), Image(450, 375, 3)};
  int side = 0;
  for (int y = 0; y < 375; ++y)
    for (int x = 0; x < 450; ++x) {
      const float main = unit.views[0].delta.at(x, y);
      if (std::abs(main - 0.25f) > 1e-3f) continue;
      const Vec3 d = left.ray(x, y);
      // The next hit past the front face, from just inside it (t in units of d from C).
      const double t0 = 1.0 / main + 1e-6;
      const std::optional<synth::Hit> hit =
          synth::intersect(scene, left.point_at(x, y, main) + d * 1e-6, d);
      if (!hit || hit->surface != 1) continue;  // the box's back or side, seen from inside
      const std::optional<synth::Hit> beyond =
          synth::intersect(scene, hit->point + d * 1e-6, d);  // then the wall
      const bool side_face = std::abs(hit->point.x - 0.6) < 1e-6;
      if (!side_face && !beyond) continue;
      const synth::Hit& hidden = side_face ? *hit : *beyond;
      const double t = side_face ? t0 + hit->t : t0 + hit->t + beyond->t;
      side += side_face;
      truth.delta.at(x, y) = static_cast<float>(1 / t);
      const synth::Colour c = synth::shade(scene, hidden);
      const double rgb[3] = {c.r, c.g, c.b};
      for (int k = 0; k < 3; ++k)
        truth.colour.at(x, y, k) =
            static_cast<std::uint8_t>(std::clamp(rgb[k], 0.0, 1.0) * 255.0 + 0.5);
    }
  ASSERT_GT(side, 1000);
  keep_seen(truth, left, unit.views[1]);
  expect_agreement("box", compare(*unit.views[0].occlusion, truth), 0.01);
}

TEST(OcclusionLayer, EverySampleLiesBehindTheMainSurface) {
  AccessUnit unit = pair_unit(synth::make_scene("boxes").value(), 480, 360);
  // A patch of unknown δ across an edge: no sample may appear there.
  for (int y = 150; y < 200; ++y)
    for (int x = 200; x < 260; ++x) unit.views[0].delta.at(x, y) = kUnknownDelta;
  ASSERT_TRUE(add_occlusion_layers(unit).ok());
  for (const ReferenceView& v : unit.views) {
    ASSERT_TRUE(v.occlusion.has_value()) << v.name;
    EXPECT_GT(layer_samples(v), 10000) << v.name;
    for (int y = 0; y < v.view.height(); ++y)
      for (int x = 0; x < v.view.width(); ++x) {
        const float d = v.occlusion->delta.at(x, y), main = v.delta.at(x, y);
        if (std::isnan(d)) {
          for (int c = 0; c < 3; ++c) ASSERT_EQ(v.occlusion->colour.at(x, y, c), 0);
          continue;
        }
        ASSERT_TRUE(is_known_delta(main)) << x << ", " << y;
        ASSERT_GE(d, 0.0f);
        ASSERT_LE(d, (1 - 0.02) * main * (1 + 1e-6)) << v.name << " " << x << ", " << y;
      }
  }
}

// A single view, so that the whole layer is inpainted: the stripes behind the box continue.
TEST(OcclusionLayer, InpaintingContinuesStripesWhereARowSmearWouldNot) {
  const synth::Scene scene = scene_of({wall(stripes()), box()});
  const View view = View::pinhole(450, 375, 450, {0, 0, 0}).value();
  AccessUnit unit;
  unit.views.push_back(reference(scene, view, "only"));
  unit.zone = ViewingZone{{-0.5, -0.1, -0.1}, {0.5, 0.1, 0.1}};
  ASSERT_TRUE(add_occlusion_layers(unit).ok());
  ASSERT_TRUE(unit.views[0].occlusion.has_value());
  const OcclusionLayer& layer = *unit.views[0].occlusion;
  const synth::Rendering truth = synth::render(scene_of({wall(stripes())}), view);

  std::vector<double> filled, smeared, true_grey;
  int delta_off = 0;
  for (int y = 0; y < 375; ++y)
    for (int x = 0; x < 450; ++x) {
      if (std::isnan(layer.delta.at(x, y))) continue;
      if (std::abs(layer.delta.at(x, y) - truth.delta.at(x, y)) > 0.01f * truth.delta.at(x, y))
        ++delta_off;
      // A row-wise smear: the colour of the nearest background pixel along the row.
      int bx = x;
      for (int k = 1; k < 450; ++k) {
        const int l = x - k, r = x + k;
        if (l >= 0 && unit.views[0].delta.at(l, y) < 0.2f) {
          bx = l;
          break;
        }
        if (r < 450 && unit.views[0].delta.at(r, y) < 0.2f) {
          bx = r;
          break;
        }
      }
      filled.push_back(grey(layer.colour, x, y));
      smeared.push_back(grey(unit.views[0].texture, bx, y));
      true_grey.push_back(grey(truth.colour, x, y));
    }
  ASSERT_GT(filled.size(), 8000u);
  EXPECT_EQ(delta_off, 0) << "the wall's δ continued behind the box";
  const double c_fill = correlation(filled, true_grey), c_smear = correlation(smeared, true_grey);
  std::printf("stripes: %zu samples, correlation with truth %.3f (row smear %.3f)\n", filled.size(),
              c_fill, c_smear);
  EXPECT_GT(c_fill, 0.7);
  EXPECT_GT(c_fill, c_smear + 0.4);
}

// The zone sets the width; max_width_px caps it.
// Without inpainting the layer keeps exactly the samples another view saw, unchanged.
TEST(OcclusionLayer, WithoutInpaintingOnlyWhatTheOtherViewSawRemains) {
  AccessUnit full = pair_unit(synth::make_scene("boxes").value(), 160, 120);
  AccessUnit seen = full;
  ASSERT_TRUE(add_occlusion_layers(full).ok());
  OcclusionLayerOptions options;
  options.inpaint = false;
  ASSERT_TRUE(add_occlusion_layers(seen, options).ok());
  for (std::size_t v = 0; v < 2; ++v) {
    ASSERT_TRUE(full.views[v].occlusion && seen.views[v].occlusion);
    const OcclusionLayer& a = *full.views[v].occlusion;
    const OcclusionLayer& b = *seen.views[v].occlusion;
    int only_inpainted = 0;
    for (std::size_t i = 0; i < a.delta.size(); ++i) {
      if (std::isnan(b.delta.data()[i])) {
        only_inpainted += !std::isnan(a.delta.data()[i]);
        continue;
      }
      ASSERT_EQ(a.delta.data()[i], b.delta.data()[i]) << i;
      for (std::size_t c = 0; c < 3; ++c)
        ASSERT_EQ(a.colour.data()[3 * i + c], b.colour.data()[3 * i + c]) << i;
    }
    EXPECT_GT(only_inpainted, 0) << v;
    EXPECT_GT(layer_samples(seen.views[v]), 0) << v;
  }
}

// A still rig watching the boxes move for 24 frames: what a box hides in the last frame it
// did not hide in every earlier one, and the layer holds that true background (inpainting
// gets its δ right there too, but not its colour); a moving rig remembers nothing.
TEST(OcclusionLayer, ASequenceRemembersTheBackgroundItSawBefore) {
  const int w = 240, h = 160;
  for (const bool rig_moves : {false, true}) {
    synth::SequenceOptions options;
    options.rig_motion = rig_moves;
    options.width = w;
    const synth::Sequence sequence = synth::make_sequence("boxes", options).value();
    OcclusionLayerSequence layers;
    AccessUnit unit;
    constexpr std::int64_t kFrames = 24;
    for (std::int64_t frame = 0; frame < kFrames; ++frame) {
      const synth::Scene scene = synth::scene_at(sequence, frame);
      const std::vector<RigCamera> rig = synth::rig_at(sequence, frame, w, h).value();
      unit = {};
      for (const RigCamera& camera : rig)
        unit.views.push_back(reference(scene, camera.view, camera.name.c_str()));
      ASSERT_TRUE(layers.add(unit).ok());
    }
    if (rig_moves) {
      EXPECT_EQ(layers.remembered_fraction(), 0.0);
      continue;
    }
    EXPECT_GT(layers.remembered_fraction(), 0.05);
    // Remembered samples are what the last frame's surfaces hide, at its δ and in its colours.
    const OcclusionLayer& layer = *unit.views[0].occlusion;
    const synth::Rendering truth =
        synth::render_behind(synth::scene_at(sequence, kFrames - 1), unit.views[0].view);
    AccessUnit alone = unit;  // the layer without memory
    ASSERT_TRUE(add_occlusion_layers(alone).ok());
    // On the samples the memory changed, against what the same layer without memory holds.
    int remembered = 0, right = 0, right_alone = 0;
    double grey_error = 0, grey_error_alone = 0;
    const OcclusionLayer& without = *alone.views[0].occlusion;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float d = layer.delta.at(x, y), d0 = without.delta.at(x, y);
        const float t = truth.delta.at(x, y);
        if (std::isnan(d) || d == d0 || std::isnan(t)) continue;
        ++remembered;
        right += std::abs(d - t) <= 0.01f * t;
        right_alone += std::abs(d0 - t) <= 0.01f * t;
        grey_error += std::abs(grey(layer.colour, x, y) - grey(truth.colour, x, y));
        grey_error_alone += std::abs(grey(without.colour, x, y) - grey(truth.colour, x, y));
      }
    std::printf(
        "sequence: %d samples from memory: %d at the hidden surface's δ (%d without memory), grey "
        "error %.2f (%.2f)\n",
        remembered, right, right_alone, grey_error / std::max(remembered, 1),
        grey_error_alone / std::max(remembered, 1));
    ASSERT_GT(remembered, 200);
    EXPECT_GE(right, 0.9 * remembered);
    EXPECT_LE(grey_error / remembered, 3.0);
    EXPECT_LT(grey_error, 0.25 * grey_error_alone);
  }
}

TEST(OcclusionLayer, WidthFollowsTheZoneAndTheCap) {
  const synth::Scene scene = scene_of({wall(smooth_texture()), box()});
  const View view = View::pinhole(450, 375, 450, {0, 0, 0}).value();
  const auto width_at_row = [&](double half_x, int cap) {
    AccessUnit unit;
    unit.views.push_back(reference(scene, view, "only"));
    unit.zone = ViewingZone{{-half_x, 0, 0}, {half_x, 0, 0}};
    OcclusionLayerOptions options;
    options.max_width_px = cap;
    EXPECT_TRUE(add_occlusion_layers(unit, options).ok());
    int width = 0;
    for (int x = 0; x < 450; ++x) width += !std::isnan(unit.views[0].occlusion->delta.at(x, 187));
    return width;
  };
  // Fronto-parallel: the box's face moves by (0.25 − 1/9.3)·450·half_x px on each side.
  const double per_unit = (0.25 - 1 / kWallZ) * 450;
  const int narrow = width_at_row(0.2, 96), wide = width_at_row(0.4, 96);
  EXPECT_NEAR(narrow, 2 * (std::ceil(0.2 * per_unit) + 1), 2);
  EXPECT_NEAR(wide, 2 * (std::ceil(0.4 * per_unit) + 1), 2);
  EXPECT_EQ(width_at_row(0.4, 10), 20);
}

TEST(OcclusionLayer, ViewsWithoutDepthEdgesGetNoLayer) {
  // A wall turned 30° about y: δ changes steadily across the image, but nowhere jumps.
  synth::Surface slanted = wall(smooth_texture());
  std::get<synth::Rectangle>(slanted.shape) = synth::make_rectangle(
      {0.5, 0.0, kWallZ}, synth::rotation({0, 1, 0}, 30 * std::numbers::pi / 180), 14.0, 10.0);
  AccessUnit unit = pair_unit(scene_of({slanted}), 240, 180);
  for (ReferenceView& v : unit.views) v.occlusion = OcclusionLayer{};  // stale layers go
  ASSERT_TRUE(add_occlusion_layers(unit).ok());
  for (const ReferenceView& v : unit.views) EXPECT_FALSE(v.occlusion.has_value()) << v.name;
}

TEST(OcclusionLayer, RejectsMismatchedSizesAndSurvivesDegenerateViews) {
  AccessUnit unit = pair_unit(scene_of({wall(smooth_texture()), box()}), 64, 48);
  AccessUnit bad = unit;
  bad.views[1].delta = DeltaMap(63, 48);
  EXPECT_EQ(add_occlusion_layers(bad).code(), ErrorCode::kSizeMismatch);
  EXPECT_FALSE(bad.views[0].occlusion.has_value()) << "left unchanged on error";
  bad = unit;
  bad.views[0].texture = Image(64, 47, 3);
  EXPECT_EQ(add_occlusion_layers(bad).code(), ErrorCode::kSizeMismatch);
  bad = unit;
  bad.views[0].texture = Image(64, 48, 1);
  EXPECT_EQ(add_occlusion_layers(bad).code(), ErrorCode::kInvalidArgument);
  OcclusionLayerOptions negative;
  negative.max_width_px = -1;
  EXPECT_EQ(add_occlusion_layers(unit, negative).code(), ErrorCode::kInvalidArgument);

  AccessUnit unknown = unit;
  for (ReferenceView& v : unknown.views) v.delta.fill(kUnknownDelta);
  ASSERT_TRUE(add_occlusion_layers(unknown).ok());
  for (const ReferenceView& v : unknown.views) EXPECT_FALSE(v.occlusion.has_value());

  // 1x1 and 2x3 views with a depth edge smaller than any patch.
  for (const int w : {1, 2, 5}) {
    AccessUnit tiny;
    for (const double cx : {0.0, 1.0}) {
      const View view = View::pinhole(w, 3, w, {cx, 0, 0}).value();
      ReferenceView v{"tiny", view, Image(w, 3, 3, 128), DeltaMap(w, 3, 1, 0.1f), {}, {}};
      v.delta.at(w - 1, 1) = 0.9f;
      tiny.views.push_back(std::move(v));
    }
    ASSERT_TRUE(add_occlusion_layers(tiny).ok()) << w;
    for (const ReferenceView& v : tiny.views) {
      if (!v.occlusion) continue;
      for (int y = 0; y < 3; ++y)
        for (int x = 0; x < w; ++x) {
          const float d = v.occlusion->delta.at(x, y);
          if (std::isnan(d)) continue;
          EXPECT_LE(d, 0.98f * v.delta.at(x, y));
        }
    }
  }
  AccessUnit empty;
  EXPECT_TRUE(add_occlusion_layers(empty).ok());
}

}  // namespace
}  // namespace stereocast
