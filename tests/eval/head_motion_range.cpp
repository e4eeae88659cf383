// How far can a head move before the synthesised views degrade? (McMillan & Bishop §3 report
// usable regions "ten or more times larger than the interpupillary distance".)
//
// On a synthetic scene with exact δ and the default placement in front of a desktop display,
// the head moves from the nominal position along one axis in steps of a quarter IPD; both
// eyes are synthesised from one reference (the left) and from two, and compared with the
// rendered ground truth. The range is the largest displacement up to which every step keeps
// the PSNR of both eyes at or above 30 dB.
//
// Usage: stereocast-eval-head-motion [--scene NAME|all] [--csv FILE]
//
// What bounds the range is what no reference saw: moving sideways by one IPD in front of the
// "boxes" scene uncovers 9% of the view, which holds nearly 90% of the squared error.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "stereocast/composite.h"
#include "stereocast/display.h"
#include "stereocast/image_metrics.h"
#include "stereocast/synth.h"

namespace stereocast {
namespace {

constexpr double kPsnrFloor = 30.0;
constexpr double kStepIpd = 0.25;
constexpr double kMaxIpd = 16.0;

struct StereoQuality {
  double whole = 99, interior = 99;  // the worse eye's PSNR: whole image, resolved pixels only
};

// A 24-inch desktop monitor at a reduced resolution, viewed from 0.6 m.
Display desktop_display() { return centred_display(0.531, 0.299, 480, 270, 0.6).value(); }

struct Setup {
  synth::Scene scene;
  std::vector<Reference> references;  // left, right
  Display display;
  Placement placement;
};

Setup make_setup(const std::string& scene_name) {
  synth::Scene scene = synth::make_scene(scene_name).value();
  const synth::Rig rig = synth::default_rig(scene, 480, 360);
  std::vector<Reference> refs;
  for (const View& v : {rig.left, rig.right}) {
    synth::Rendering r = synth::render(scene, v);
    refs.push_back(Reference::create(v, std::move(r.colour), std::move(r.delta)).value());
  }
  const Display display = desktop_display();
  const Vec3 centres[] = {rig.left.C(), rig.right.C()};
  const Placement placement =
      default_placement(display, rig.left, refs[0].delta(), centres).value();
  return {std::move(scene), std::move(refs), display, placement};
}

// The worse of the two eyes' PSNR for a head at `head`; nothing if an eye is behind the screen.
// "Interior" leaves out silhouettes, creases and grazing surfaces (synth::resolved_pixels),
// whose point-sampled edges cost a full-contrast error for any sub-pixel shift.
std::optional<StereoQuality> stereo_psnr(const Setup& s, const Vec3& head, int reference_count) {
  Pose pose;
  pose.p = head;
  const EyePair eyes = eyes_for_pose(s.display, pose);
  const Reference* refs[] = {&s.references[0], &s.references[1]};
  StereoQuality worst;
  WarpedImage out;
  SynthesisScratch scratch;
  for (const Vec3& eye : {eyes.left, eyes.right}) {
    const Result<View> tracker_view = s.display.eye_view(eye);
    if (!tracker_view.ok()) return std::nullopt;
    const View desired = s.placement.view_to_scene(*tracker_view);
    synthesize_view({refs, std::size_t(reference_count)}, desired, WarpOptions{}, out, scratch);
    const synth::Rendering truth = synth::render(s.scene, desired);
    worst.whole = std::min(worst.whole, psnr(out.colour, truth.colour));
    worst.interior =
        std::min(worst.interior,
                 psnr(out.colour, truth.colour, synth::resolved_pixels(s.scene, desired, truth)));
  }
  return worst;
}

struct Direction {
  const char* name;
  Vec3 axis;  // tracker frame: x right, y up, z toward the viewer
};

}  // namespace
}  // namespace stereocast

int main(int argc, char** argv) {
  using namespace stereocast;
  std::string scene_arg = "all", csv_path;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scene") && i + 1 < argc)
      scene_arg = argv[++i];
    else if (!std::strcmp(argv[i], "--csv") && i + 1 < argc)
      csv_path = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--scene NAME|all] [--csv FILE]\n", argv[0]);
      return 2;
    }
  }
  const std::vector<std::string> scenes =
      scene_arg == "all" ? synth::scene_names() : std::vector<std::string>{scene_arg};
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "scene,direction,references,displacement_ipd,psnr_db,interior_psnr_db\n";
  }
  for (const std::string& scene : scenes) {
    if (!synth::make_scene(scene).ok()) {
      std::fprintf(stderr, "unknown scene '%s'\n", scene.c_str());
      return 2;
    }
    const Setup s = make_setup(scene);
    const double ipd = s.display.viewer().ipd_m;
    const Direction directions[] = {{"right", {1, 0, 0}},   {"left", {-1, 0, 0}},
                                    {"up", {0, 1, 0}},      {"down", {0, -1, 0}},
                                    {"toward", {0, 0, -1}}, {"away", {0, 0, 1}}};
    std::printf(
        "Head-motion range on '%s': the largest head displacement (IPDs, steps of %.2f, "
        "IPD %.0f mm) up to which both eyes keep PSNR >= %.0f dB\n\n",
        scene.c_str(), kStepIpd, ipd * 1000, kPsnrFloor);
    std::printf(
        "| direction | 1 reference, whole image | 2 references, whole image | "
        "1 reference, interior | 2 references, interior |\n|---|---|---|---|---|\n");
    for (const Direction& d : directions) {
      double range[2][2] = {{0, 0}, {0, 0}};  // [references - 1][whole, interior]
      for (int refs = 1; refs <= 2; ++refs) {
        bool within[2] = {true, true};
        for (double k = 0; k <= kMaxIpd + 1e-9; k += kStepIpd) {
          const std::optional<StereoQuality> q =
              stereo_psnr(s, s.display.nominal_eye() + d.axis * (k * ipd), refs);
          if (!q) break;  // an eye reached the screen
          if (csv.is_open())
            csv << scene << ',' << d.name << ',' << refs << ',' << k << ',' << q->whole << ','
                << q->interior << '\n';
          const double measures[2] = {q->whole, q->interior};
          for (int m = 0; m < 2; ++m) {
            within[m] = within[m] && measures[m] >= kPsnrFloor;
            if (within[m]) range[refs - 1][m] = k;
          }
          if (!within[0] && !within[1]) break;
        }
      }
      std::printf("| %s | %.2f | %.2f | %.2f | %.2f |\n", d.name, range[0][0], range[1][0],
                  range[0][1], range[1][1]);
    }
    std::printf("\n");
  }
  return 0;
}
