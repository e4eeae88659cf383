// How far can a head move before the synthesised views degrade? (McMillan & Bishop §3 report
// usable regions "ten or more times larger than the interpupillary distance".)
//
// On a synthetic scene with exact δ and the default placement in front of a desktop display,
// the head moves from the nominal position along one axis in steps of a quarter IPD; both
// eyes are synthesised from one reference (the left) and from two, each unit written as a
// lossless stream and shown through the Decoder as stereocast-dec shows it, and compared with
// the rendered ground truth. The range is the largest displacement up to which every step keeps
// the PSNR of both eyes at or above 30 dB.
//
// Usage: stereocast-eval-head-motion [--scene NAME|all] [--csv FILE] [--figure DIR] [--bench]
//
// With two references and the head up to kFillIpd away along each axis, the residual hole
// filling's rules (HoleFill) are compared on the same synthesised views: each view's holes
// are filled again with each rule (the fill reads covered pixels only), and PSNR and SSIM
// are reported over the disoccluded pixels apart from the rest. --figure writes a crop of
// the truth and each fill at a wide disocclusion; --bench times each rule at 1080p.
//
// What bounds the range is what no reference saw: moving sideways by one IPD in front of the
// "boxes" scene uncovers 9% of the view, which holds nearly 90% of the squared error.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "stereocast/composite.h"
#include "stereocast/decoder.h"
#include "stereocast/display.h"
#include "stereocast/image_io.h"
#include "stereocast/image_metrics.h"
#include "stereocast/occlusion_layer.h"
#include "stereocast/synth.h"

namespace stereocast {
namespace {

constexpr double kPsnrFloor = 30.0;
constexpr double kStepIpd = 0.25;
constexpr double kMaxIpd = 16.0;
constexpr double kFillIpd = 4.0;  // the hole-fill comparison's range
constexpr HoleFill kRules[] = {HoleFill::kNearestBackground, HoleFill::kBackgroundReflection,
                               HoleFill::kPeriodicExtension};
constexpr int kRuleCount = 3;

// SSIM (Wang et al. 2004) of the luma of two RGB images, per pixel: 11x11 Gaussian window,
// sigma 1.5, the image's edge clamped.
Plane<float> ssim_map(const Image& a, const Image& b) {
  const int W = a.width(), H = a.height();
  float g[11], total = 0;
  for (int i = 0; i < 11; ++i)
    total += g[i] = float(std::exp(-(i - 5) * (i - 5) / (2 * 1.5 * 1.5)));
  for (float& v : g) v /= total;
  // The five local moments' sources, then a separable blur of each.
  std::array<Plane<float>, 5> m;
  for (Plane<float>& p : m) p = Plane<float>(W, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const auto luma = [&](const Image& i) {
        return 0.299f * i.at(x, y, 0) + 0.587f * i.at(x, y, 1) + 0.114f * i.at(x, y, 2);
      };
      const float u = luma(a), v = luma(b);
      m[0].at(x, y) = u, m[1].at(x, y) = v, m[2].at(x, y) = u * u, m[3].at(x, y) = v * v;
      m[4].at(x, y) = u * v;
    }
  Plane<float> tmp(W, H);
  for (Plane<float>& p : m) {
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        float s = 0;
        for (int i = 0; i < 11; ++i) s += g[i] * p.at(std::clamp(x + i - 5, 0, W - 1), y);
        tmp.at(x, y) = s;
      }
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        float s = 0;
        for (int i = 0; i < 11; ++i) s += g[i] * tmp.at(x, std::clamp(y + i - 5, 0, H - 1));
        p.at(x, y) = s;
      }
  }
  const float c1 = 6.5025f, c2 = 58.5225f;  // (0.01 * 255)^2, (0.03 * 255)^2
  Plane<float> out(W, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float mu = m[0].at(x, y), mv = m[1].at(x, y);
      const float su = m[2].at(x, y) - mu * mu, sv = m[3].at(x, y) - mv * mv;
      const float cov = m[4].at(x, y) - mu * mv;
      out.at(x, y) =
          (2 * mu * mv + c1) * (2 * cov + c2) / ((mu * mu + mv * mv + c1) * (su + sv + c2));
    }
  return out;
}

// Squared error and SSIM summed over a set of pixels, to pool over views.
struct Pooled {
  double sse = 0, ssim = 0, pixels = 0;
  double psnr() const { return sse > 0 ? 10 * std::log10(255.0 * 255.0 * 3 * pixels / sse) : 99; }
  double mean_ssim() const { return pixels > 0 ? ssim / pixels : 1; }
};

// [rule (kRules)][0: disoccluded (out.holes), 1: the rest]
using FillQuality = std::array<std::array<Pooled, 2>, kRuleCount>;
// [0: layers inpainted, 1: layers of what was seen][0: disoccluded without layers, 1: the rest]
using LayerQuality = std::array<std::array<Pooled, 2>, 2>;

void pool(const Image& got, const Image& truth, const Mask& holes, std::array<Pooled, 2>& into) {
  const Plane<float> ssim = ssim_map(got, truth);
  for (int y = 0; y < got.height(); ++y)
    for (int x = 0; x < got.width(); ++x) {
      Pooled& p = into[holes.at(x, y) ? 0 : 1];
      for (int c = 0; c < 3; ++c) {
        const double d = double(got.at(x, y, c)) - truth.at(x, y, c);
        p.sse += d * d;
      }
      p.ssim += ssim.at(x, y);
      p.pixels += 1;
    }
}

struct StereoQuality {
  double whole = 99, interior = 99;  // the worse eye's PSNR: whole image, resolved pixels only
};

// A 24-inch desktop monitor at a reduced resolution, viewed from 0.6 m.
Display desktop_display() { return centred_display(0.531, 0.299, 480, 270, 0.6).value(); }

// The configurations the range is measured for.
enum class Config { kOne, kTwo, kTwoLayered, kTwoSeen, kTwoTrue };
constexpr int kConfigCount = 5;

struct Setup {
  synth::Scene scene;
  // What a receiver shows in each configuration: the unit through a lossless stream and the
  // Decoder, as stereocast-dec decodes it. kOne: the left view alone; kTwo: left and right;
  // kTwoLayered: with their occlusion layers; kTwoSeen: with layers of what the other
  // reference saw only; kTwoTrue: with the true hidden surface on the layers' pixels.
  std::array<Decoder, kConfigCount> receivers;
  Display display;
  Placement placement;
  double layer_share = 0;  // of the references' pixels that have a layer sample
};

// A Decoder whose current unit is `unit`, written as a lossless stream.
Decoder receiver_of(const AccessUnit& unit) {
  StreamWriter writer{StreamOptions{}};
  DecoderOptions options;
  options.threads = 2;
  Status added = writer.add(unit);
  Result<Decoder> decoder = added.ok() ? Decoder::of_whole_stream(writer.finish(), options)
                                       : Result<Decoder>(std::move(added));
  if (!decoder.ok()) {
    std::fprintf(stderr, "the unit's stream: %s\n", decoder.status().message().c_str());
    std::exit(1);
  }
  return std::move(*decoder);
}

// The layer an encoder could at best send on the pixels of `layer`: the true nearest surface
// behind what `view` sees there (synth::render_behind). An upper bound for the evaluation
// only: no encoder has it.
OcclusionLayer true_layer(const synth::Scene& scene, const View& view,
                          const OcclusionLayer& layer) {
  synth::Rendering behind = synth::render_behind(scene, view);
  for (std::size_t i = 0; i < behind.delta.size(); ++i)
    if (std::isnan(layer.delta.data()[i])) behind.delta.data()[i] = kUnknownDelta;
  return {std::move(behind.colour), std::move(behind.delta)};
}

// The zone the layers are made for: the head within ±5 IPD sideways, ±2 IPD up and down,
// ±3 IPD toward and away from the nominal position (the targets of the range below), as
// the scene-frame box of that tracker-frame box's corners.
ViewingZone eval_zone(const Display& display, const Placement& placement) {
  const double ipd = display.viewer().ipd_m;
  const Vec3 half{5 * ipd + ipd / 2, 2 * ipd, 3 * ipd};  // + half an IPD: the eyes, not the head
  ViewingZone z{Vec3{1e300, 1e300, 1e300}, Vec3{-1e300, -1e300, -1e300}};
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 t =
        display.nominal_eye() + Vec3{corner & 1 ? half.x : -half.x, corner & 2 ? half.y : -half.y,
                                     corner & 4 ? half.z : -half.z};
    const Vec3 x = placement.to_scene(t);
    z.min = {std::min(z.min.x, x.x), std::min(z.min.y, x.y), std::min(z.min.z, x.z)};
    z.max = {std::max(z.max.x, x.x), std::max(z.max.y, x.y), std::max(z.max.z, x.z)};
  }
  return z;
}

Setup make_setup(const std::string& scene_name) {
  synth::Scene scene = synth::make_scene(scene_name).value();
  const synth::Rig rig = synth::default_rig(scene, 480, 360);
  AccessUnit unit;
  for (const View& v : {rig.left, rig.right}) {
    synth::Rendering r = synth::render(scene, v);
    unit.views.push_back({"cam", v, std::move(r.colour), std::move(r.delta), {}});
  }
  const Display display = desktop_display();
  const Vec3 centres[] = {rig.left.C(), rig.right.C()};
  const Placement placement =
      default_placement(display, rig.left, unit.views[0].delta, centres).value();
  unit.zone = eval_zone(display, placement);
  // The layers as the encoder makes them, from the two references alone.
  const auto with_layers = [&](bool inpaint) {
    AccessUnit u = unit;
    OcclusionLayerOptions options;
    options.inpaint = inpaint;
    if (const Status made = add_occlusion_layers(u, options); !made.ok())
      std::fprintf(stderr, "occlusion layers: %s\n", made.message().c_str());
    return u;
  };
  const AccessUnit layered = with_layers(true), seen = with_layers(false);
  AccessUnit oracle = layered, one = unit;
  double samples = 0, pixels = 0;
  for (ReferenceView& v : oracle.views) {
    pixels += double(v.delta.size());
    if (!v.occlusion) continue;
    for (std::size_t k = 0; k < v.occlusion->delta.size(); ++k)
      samples += !std::isnan(v.occlusion->delta.data()[k]);
    v.occlusion = true_layer(scene, v.view, *v.occlusion);
  }
  one.views.erase(one.views.begin() + 1, one.views.end());
  return {std::move(scene),
          {receiver_of(one), receiver_of(unit), receiver_of(layered), receiver_of(seen),
           receiver_of(oracle)},
          display,
          placement,
          samples / pixels};
}

// The worse of the two eyes' PSNR for a head at `head`; nothing if an eye is behind the screen.
// "Interior" leaves out silhouettes, creases and grazing surfaces (synth::resolved_pixels),
// whose point-sampled edges cost a full-contrast error for any sub-pixel shift.
// When `fill` is given, each eye's holes are filled again with each rule and pooled into it.

// With `layers` (for kTwo), each eye is synthesised again with each kind of layer and pooled
// over the pixels that were holes without them.
std::optional<StereoQuality> stereo_psnr(Setup& s, const Vec3& head, Config config,
                                         FillQuality* fill = nullptr,
                                         LayerQuality* layers = nullptr) {
  Pose pose;
  pose.p = head;
  const EyePair eyes = eyes_for_pose(s.display, pose);
  std::vector<View> desired;
  for (const Vec3& eye : {eyes.left, eyes.right}) {
    const Result<View> tracker_view = s.display.eye_view(eye);
    if (!tracker_view.ok()) return std::nullopt;
    desired.push_back(s.placement.view_to_scene(*tracker_view));
  }
  std::array<WarpedImage, 2> out;
  s.receivers[int(config)].render(desired, out);
  // Each kind of layer's eyes, for the pooled comparison over the pixels `out` left as holes.
  std::array<std::array<WarpedImage, 2>, 2> layered;
  for (int l = 0; layers && l < 2; ++l)
    s.receivers[int(l == 0 ? Config::kTwoLayered : Config::kTwoSeen)].render(desired, layered[l]);
  StereoQuality worst;
  for (int e = 0; e < 2; ++e) {
    const synth::Rendering truth = synth::render(s.scene, desired[e]);
    worst.whole = std::min(worst.whole, psnr(out[e].colour, truth.colour));
    worst.interior = std::min(
        worst.interior,
        psnr(out[e].colour, truth.colour, synth::resolved_pixels(s.scene, desired[e], truth)));
    for (int r = 0; fill && r < kRuleCount; ++r) {
      WarpedImage refilled = out[e];
      fill_holes_from_background(refilled, kRules[r]);
      pool(refilled.colour, truth.colour, out[e].holes, (*fill)[r]);
    }
    for (int l = 0; layers && l < 2; ++l)
      pool(layered[l][e].colour, truth.colour, out[e].holes, (*layers)[l]);
  }
  return worst;
}

struct Direction {
  const char* name;
  Vec3 axis;  // tracker frame: x right, y up, z toward the viewer
};

// `image`'s w x h window at (x0, y0), each pixel repeated `zoom` times, into `out` at (ox, 0).
void paste_zoomed(const Image& image, int x0, int y0, int w, int h, int zoom, int ox, Image& out) {
  for (int y = 0; y < h * zoom; ++y)
    for (int x = 0; x < w * zoom; ++x)
      for (int c = 0; c < 3; ++c) out.at(ox + x, y, c) = image.at(x0 + x / zoom, y0 + y / zoom, c);
}

// The left eye for a head at `head`, two references: where its holes are densest, a crop of
// (holes in magenta over the truth | truth | each rule of kRules).
Status write_figure(Setup& s, const Vec3& head, const std::string& path) {
  Pose pose;
  pose.p = head;
  const View desired[] = {
      s.placement.view_to_scene(*s.display.eye_view(eyes_for_pose(s.display, pose).left))};
  WarpedImage eye[1];
  s.receivers[int(Config::kTwo)].render(desired, eye);
  const WarpedImage& out = eye[0];
  const Image truth = synth::render(s.scene, desired[0]).colour;
  constexpr int kW = 120, kH = 90, kZoom = 3, kGap = 4;
  int best = -1, bx = 0, by = 0;
  for (int y0 = 0; y0 + kH <= desired[0].height(); y0 += 6)
    for (int x0 = 0; x0 + kW <= desired[0].width(); x0 += 6) {
      int n = 0;
      for (int y = y0; y < y0 + kH; ++y)
        for (int x = x0; x < x0 + kW; ++x) n += out.holes.at(x, y);
      if (n > best) best = n, bx = x0, by = y0;
    }
  Image marked = truth;
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x)
      if (out.holes.at(x, y)) marked.at(x, y, 0) = marked.at(x, y, 2) = 255, marked.at(x, y, 1) = 0;
  const int panel = kW * kZoom;
  constexpr int kPanels = 2 + kRuleCount;
  Image figure(kPanels * panel + (kPanels - 1) * kGap, kH * kZoom, 3, 255);
  const Image* panels[kPanels] = {&marked, &truth};
  std::array<WarpedImage, kRuleCount> filled;
  for (int r = 0; r < kRuleCount; ++r) {
    filled[r] = out;
    fill_holes_from_background(filled[r], kRules[r]);
    panels[2 + r] = &filled[r].colour;
  }
  for (int i = 0; i < kPanels; ++i)
    paste_zoomed(*panels[i], bx, by, kW, kH, kZoom, i * (panel + kGap), figure);
  std::printf("figure %s: crop %dx%d at (%d, %d) of the left eye, %.1f%% of it disoccluded\n",
              path.c_str(), kW, kH, bx, by, 100.0 * best / (kW * kH));
  return write_image(path, figure);
}

// The fill's cost at 1080p: the left reference alone warped to a view one baseline to its
// left (wide disocclusions), filled by each rule; the median of 11 runs.
void bench_1080p(const std::string& scene_name) {
  const synth::Scene scene = synth::make_scene(scene_name).value();
  const synth::Rig rig = synth::default_rig(scene, 1920, 1080);
  synth::Rendering r = synth::render(scene, rig.left);
  const Reference ref =
      Reference::create(rig.left, std::move(r.colour), std::move(r.delta)).value();
  const View desired =
      View::from_p(rig.left.C() * 2.0 - rig.right.C(), rig.left.P(), 1920, 1080).value();
  const WarpedImage warped = warp(ref, desired);
  std::printf("| %s | %.1f%% |", scene_name.c_str(), 100 * warped.hole_fraction());
  for (const HoleFill rule : kRules) {
    std::vector<double> ms;
    for (int i = 0; i < 11; ++i) {
      WarpedImage image = warped;
      const auto t0 = std::chrono::steady_clock::now();
      fill_holes_from_background(image, rule);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::nth_element(ms.begin(), ms.begin() + 5, ms.end());
    std::printf(" %.2f |", ms[5]);
  }
  std::printf("\n");
}

void print_fill_row(const char* name, const FillQuality& q) {
  const double disoccluded = q[0][0].pixels / (q[0][0].pixels + q[0][1].pixels);
  std::printf("| %s | %.2f%% |", name, 100 * disoccluded);
  for (int r = 0; r < kRuleCount; ++r) std::printf("%s%.2f", r ? " / " : " ", q[r][0].psnr());
  std::printf(" |");
  for (int r = 0; r < kRuleCount; ++r) std::printf("%s%.4f", r ? " / " : " ", q[r][0].mean_ssim());
  std::printf(" | %.2f |", q[0][1].psnr());
  for (int r = 0; r < kRuleCount; ++r) std::printf("%s%.4f", r ? " / " : " ", q[r][1].mean_ssim());
  std::printf(" |\n");
}

// Whole-image PSNR of each rule (disoccluded and the rest pooled).
double whole_psnr(const FillQuality& q, int rule) {
  Pooled p = q[rule][0];
  p.sse += q[rule][1].sse;
  p.pixels += q[rule][1].pixels;
  return p.psnr();
}

}  // namespace
}  // namespace stereocast

int main(int argc, char** argv) {
  using namespace stereocast;
  std::string scene_arg = "all", csv_path, figure_dir;
  bool bench = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scene") && i + 1 < argc)
      scene_arg = argv[++i];
    else if (!std::strcmp(argv[i], "--csv") && i + 1 < argc)
      csv_path = argv[++i];
    else if (!std::strcmp(argv[i], "--figure") && i + 1 < argc)
      figure_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--bench"))
      bench = true;
    else {
      std::fprintf(stderr, "usage: %s [--scene NAME|all] [--csv FILE] [--figure DIR] [--bench]\n",
                   argv[0]);
      return 2;
    }
  }
  const std::vector<std::string> scenes =
      scene_arg == "all" ? synth::scene_names() : std::vector<std::string>{scene_arg};
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "scene,direction,references,occlusion_layers,displacement_ipd,psnr_db,interior_psnr_"
           "db\n";
  }
  for (const std::string& scene : scenes) {
    if (!synth::make_scene(scene).ok()) {
      std::fprintf(stderr, "unknown scene '%s'\n", scene.c_str());
      return 2;
    }
    Setup s = make_setup(scene);
    const double ipd = s.display.viewer().ipd_m;
    const Direction directions[] = {{"right", {1, 0, 0}},   {"left", {-1, 0, 0}},
                                    {"up", {0, 1, 0}},      {"down", {0, -1, 0}},
                                    {"toward", {0, 0, -1}}, {"away", {0, 0, 1}}};
    std::printf(
        "Head-motion range on '%s': the largest head displacement (IPDs, steps of %.2f, "
        "IPD %.0f mm) up to which both eyes keep PSNR >= %.0f dB\n\n",
        scene.c_str(), kStepIpd, ipd * 1000, kPsnrFloor);
    std::printf(
        "| direction | 1 reference | 2 references | 2 references, occlusion layers | 2 "
        "references, layers of what was seen | 2 references, true layers (bound) | 1 "
        "reference, interior | 2 references, interior | 2 references, layers, interior | 2 "
        "references, layers seen, interior | 2 references, true layers, interior |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n");
    FillQuality all_fill{}, nominal_fill{};
    std::vector<FillQuality> direction_fill;
    std::vector<LayerQuality> direction_layers;
    for (const Direction& d : directions) {
      FillQuality& fill = direction_fill.emplace_back();
      LayerQuality& layers = direction_layers.emplace_back();
      double range[kConfigCount][2] = {};  // [configuration][whole, interior]
      for (int c = 0; c < kConfigCount; ++c) {
        const Config config = Config(c);
        bool within[2] = {true, true};
        for (double k = 0; k <= kMaxIpd + 1e-9; k += kStepIpd) {
          const bool compare_fill = config == Config::kTwo && k <= kFillIpd + 1e-9;
          FillQuality step{};
          const std::optional<StereoQuality> q =
              stereo_psnr(s, s.display.nominal_eye() + d.axis * (k * ipd), config,
                          compare_fill ? &step : nullptr, compare_fill ? &layers : nullptr);
          if (!q) break;  // an eye reached the screen
          if (csv.is_open())
            csv << scene << ',' << d.name << ',' << (config == Config::kOne ? 1 : 2) << ','
                << (config == Config::kTwoLayered ? "inpainted"
                    : config == Config::kTwoSeen  ? "seen"
                    : config == Config::kTwoTrue  ? "true"
                                                  : "none")
                << ',' << k << ',' << q->whole << ',' << q->interior << '\n';
          const double measures[2] = {q->whole, q->interior};
          for (int m = 0; m < 2; ++m) {
            within[m] = within[m] && measures[m] >= kPsnrFloor;
            if (within[m]) range[c][m] = k;
          }
          for (int r = 0; r < kRuleCount; ++r)
            for (int m = 0; m < 2; ++m) {
              // The nominal position is every direction's first step: counted once.
              FillQuality* sums[] = {
                  &fill, k == 0 ? (&d == directions ? &nominal_fill : nullptr) : &all_fill};
              for (FillQuality* sum : sums) {
                if (!sum) continue;
                (*sum)[r][m].sse += step[r][m].sse;
                (*sum)[r][m].ssim += step[r][m].ssim;
                (*sum)[r][m].pixels += step[r][m].pixels;
              }
            }
          if (!within[0] && !within[1] && !compare_fill) break;
        }
      }
      std::printf("| %s |", d.name);
      for (int m = 0; m < 2; ++m)
        for (int c = 0; c < kConfigCount; ++c) std::printf(" %.2f |", range[c][m]);
      std::printf("\n");
    }
    std::printf(
        "\nOcclusion layers (encoder, zone ±5 IPD sideways, ±2 up and down, ±3 toward "
        "and away): %.1f%% of the references' pixels\n",
        100 * s.layer_share);
    std::printf(
        "\nResidual hole filling on '%s', two references, both eyes, head 0..%.0f IPD along each "
        "axis (steps of %.2f): PSNR (pooled) and mean SSIM (luma, 11x11 Gaussian) over the "
        "disoccluded pixels and over the rest; nearest background / background reflection / "
        "periodic "
        "extension\n\n",
        scene.c_str(), kFillIpd, kStepIpd);
    std::printf(
        "| direction | disoccluded | PSNR disoccluded (dB) | SSIM disoccluded | PSNR rest (dB) | "
        "SSIM rest |\n|---|---|---|---|---|---|\n");
    for (std::size_t i = 0; i < direction_fill.size(); ++i)
      print_fill_row(directions[i].name, direction_fill[i]);
    // all_fill holds every direction's steps past the nominal one, which nominal_fill holds.
    for (int r = 0; r < kRuleCount; ++r)
      for (int m = 0; m < 2; ++m) {
        all_fill[r][m].sse += nominal_fill[r][m].sse;
        all_fill[r][m].ssim += nominal_fill[r][m].ssim;
        all_fill[r][m].pixels += nominal_fill[r][m].pixels;
      }
    print_fill_row("all", all_fill);
    print_fill_row("nominal", nominal_fill);
    std::printf(
        "\nOcclusion layers on '%s', the same views: over the pixels that are holes without "
        "layers, no layer (nearest background fill) / layers inpainted / layers of what was "
        "seen\n\n| direction | PSNR (dB) | SSIM |\n|---|---|---|\n",
        scene.c_str());
    for (std::size_t i = 0; i < direction_layers.size(); ++i) {
      const Pooled& none = direction_fill[i][0][0];
      const auto& l = direction_layers[i];
      std::printf("| %s | %.2f / %.2f / %.2f | %.4f / %.4f / %.4f |\n", directions[i].name,
                  none.psnr(), l[0][0].psnr(), l[1][0].psnr(), none.mean_ssim(),
                  l[0][0].mean_ssim(), l[1][0].mean_ssim());
    }
    std::printf("\nWhole image at the nominal position: %.3f / %.3f / %.3f dB\n\n",
                whole_psnr(nominal_fill, 0), whole_psnr(nominal_fill, 1),
                whole_psnr(nominal_fill, 2));
    if (!figure_dir.empty()) {
      const Status written = write_figure(s, s.display.nominal_eye() + Vec3{1, 0, 0} * (3 * ipd),
                                          figure_dir + "/hole_fill_" + scene + ".png");
      if (!written.ok()) {
        std::fprintf(stderr, "%s\n", written.message().c_str());
        return 1;
      }
    }
  }
  if (bench) {
    std::printf(
        "Residual hole filling at 1920x1080 (one reference warped one baseline beyond it), "
        "median ms\n\n| scene | holes | nearest background | background reflection | periodic "
        "extension |\n|---|---|---|---|---|\n");
    for (const std::string& scene : scenes) bench_1080p(scene);
  }
  return 0;
}
