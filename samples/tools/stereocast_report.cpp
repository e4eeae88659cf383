// stereocast-report: one command, one HTML page with pictures of the whole chain on a
// synthetic scene — the references, their δ maps, the stream, the synthesised eye views and
// their hole masks, quality against head displacement (with one and two references) and the
// time each stage takes.
//
//   stereocast-report [--scene NAME] -o DIR      (then open DIR/index.html)
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "stereocast/bitstream.h"
#include "stereocast/decoder.h"
#include "stereocast/encoder.h"
#include "stereocast/image_io.h"
#include "stereocast/image_metrics.h"
#include "stereocast/stereo_layout.h"
#include "stereocast/synth.h"

#ifndef STEREOCAST_VERSION
#define STEREOCAST_VERSION "unknown"
#endif

namespace stereocast::report {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// δ as a picture: near is bright yellow, far dark blue (a perceptually ordered ramp).
Image delta_picture(const DeltaMap& delta) {
  float lo = INFINITY, hi = 0;
  for (std::size_t i = 0; i < delta.size(); ++i)
    if (is_known_delta(delta.data()[i]))
      lo = std::min(lo, delta.data()[i]), hi = std::max(hi, delta.data()[i]);
  static constexpr float kRamp[5][3] = {{0.27f, 0.00f, 0.33f},
                                        {0.23f, 0.32f, 0.55f},
                                        {0.13f, 0.57f, 0.55f},
                                        {0.37f, 0.79f, 0.38f},
                                        {0.99f, 0.91f, 0.14f}};
  Image out(delta.width(), delta.height(), 3);
  for (std::size_t i = 0; i < delta.size(); ++i) {
    const float d = delta.data()[i];
    const float t = is_known_delta(d) && hi > lo ? (d - lo) / (hi - lo) * 4 : 0;
    const int k = std::min(3, int(t));
    for (int c = 0; c < 3; ++c)
      out.data()[3 * i + c] =
          std::uint8_t(255 * (kRamp[k][c] + (t - float(k)) * (kRamp[k + 1][c] - kRamp[k][c])));
  }
  return out;
}

Image hole_picture(const WarpedImage& w) {
  Image out = w.colour;
  for (std::size_t p = 0; p < w.holes.size(); ++p)
    if (w.holes.data()[p])
      out.data()[3 * p] = 255, out.data()[3 * p + 1] = 0, out.data()[3 * p + 2] = 255;
  return out;
}

struct Curve {
  std::string label, colour;
  std::vector<std::pair<double, double>> points;  // (displacement in IPDs, PSNR dB)
};

// An SVG line plot of PSNR against head displacement.
std::string svg_plot(const std::vector<Curve>& curves) {
  const double x0 = -4, x1 = 4, y0 = 15, y1 = 45, W = 560, H = 300, L = 50, B = 40;
  const auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - 10); };
  const auto py = [&](double y) {
    return H - B - (std::clamp(y, y0, y1) - y0) / (y1 - y0) * (H - B - 10);
  };
  std::string s =
      "<svg xmlns='http://www.w3.org/2000/svg' width='560' height='300' font-size='12' "
      "font-family='sans-serif'><rect width='560' height='300' fill='white'/>";
  for (double y = y0; y <= y1; y += 5)
    s += "<line x1='" + std::to_string(L) + "' x2='" + std::to_string(W - 10) + "' y1='" +
         std::to_string(py(y)) + "' y2='" + std::to_string(py(y)) +
         "' stroke='#ddd'/><text x='8' y='" + std::to_string(py(y) + 4) + "'>" +
         std::to_string(int(y)) + " dB</text>";
  for (double x = x0; x <= x1; x += 1)
    s += "<text x='" + std::to_string(px(x) - 6) + "' y='" + std::to_string(H - B + 16) + "'>" +
         std::to_string(int(x)) + "</text>";
  s += "<text x='" + std::to_string(W / 2 - 90) + "' y='" + std::to_string(H - 6) +
       "'>head displacement sideways (IPDs)</text>";
  s += "<line x1='" + std::to_string(L) + "' x2='" + std::to_string(W - 10) + "' y1='" +
       std::to_string(py(30)) + "' y2='" + std::to_string(py(30)) +
       "' stroke='#888' stroke-dasharray='4 3'/>";
  int legend = 0;
  for (const Curve& c : curves) {
    std::string pts;
    for (const auto& [x, y] : c.points)
      pts += std::to_string(px(x)) + "," + std::to_string(py(y)) + " ";
    s += "<polyline fill='none' stroke-width='2' stroke='" + c.colour + "' points='" + pts + "'/>";
    s += "<text x='" + std::to_string(L + 10) + "' y='" + std::to_string(20 + 16 * legend++) +
         "' fill='" + c.colour + "'>" + c.label + "</text>";
  }
  return s + "</svg>";
}

Status run(const std::string& scene_name, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const auto in_dir = [&](const std::string& f) {
    return (std::filesystem::path(dir) / f).string();
  };
  STEREOCAST_ASSIGN_OR_RETURN(synth::Scene scene, synth::make_scene(scene_name));
  const synth::Rig rig = synth::default_rig(scene, 480, 360);
  const synth::Rendering l = synth::render(scene, rig.left), r = synth::render(scene, rig.right);
  // Encode from the exact δ (rendered content is never re-estimated), stream, decode.
  EncodeDiagnostics diagnostics;
  ViewInput left{RigCamera{"left", rig.left, {}, {}}, l.colour, l.delta};
  ViewInput right{RigCamera{"right", rig.right, {}, {}}, r.colour, r.delta};
  auto t = Clock::now();
  STEREOCAST_ASSIGN_OR_RETURN(std::vector<ReferenceView> views,
                              encode_frame(left, right, EncoderOptions{}, &diagnostics));
  AccessUnit unit;
  unit.views = std::move(views);
  StreamWriter writer{StreamOptions{}};
  STEREOCAST_RETURN_IF_ERROR(writer.add(unit));
  const std::vector<std::uint8_t> bytes = writer.finish();
  // The left view alone, for the one-reference curve: the paper's minimal broadcast.
  AccessUnit lone = unit;
  lone.views.erase(lone.views.begin() + 1, lone.views.end());
  StreamWriter lone_writer{StreamOptions{}};
  STEREOCAST_RETURN_IF_ERROR(lone_writer.add(lone));
  const std::vector<std::uint8_t> lone_bytes = lone_writer.finish();
  const double encode_s = seconds_since(t);
  // Both streams received as any receiver does, through the Decoder.
  t = Clock::now();
  Decoder pair_decoder, lone_decoder;
  for (auto [decoder, stream] : {std::pair{&pair_decoder, &bytes}, {&lone_decoder, &lone_bytes}}) {
    decoder->push(*stream);
    decoder->close();
    STEREOCAST_ASSIGN_OR_RETURN(const bool decoded, decoder->next_unit());
    if (!decoded) return Status(ErrorCode::kCorruptStream, "the stream did not read back");
  }
  const double decode_s = seconds_since(t);
  // The same pair with δ estimated from the images, for the encoder's stage times.
  EncodeDiagnostics estimated;
  left.known_delta.reset();
  right.known_delta.reset();
  if (!encode_frame(left, right, EncoderOptions{}, &estimated).ok()) estimated = {};
  const UnitReferences& refs = pair_decoder.unit();
  for (int i = 0; i < 2; ++i) {
    const char* side = i == 0 ? "left" : "right";
    STEREOCAST_RETURN_IF_ERROR(write_image(in_dir(std::string("reference_") + side + ".png"),
                                           refs.references[i].colour()));
    STEREOCAST_RETURN_IF_ERROR(write_image(in_dir(std::string("delta_") + side + ".png"),
                                           delta_picture(refs.references[i].delta())));
  }
  // One placement for both: the pair's default, so that the curves share their head positions.
  const Display display = centred_display(0.531, 0.299, 480, 270, 0.6).value();
  pair_decoder.set_display(DisplaySetup{display, std::nullopt});
  STEREOCAST_ASSIGN_OR_RETURN(const Placement placement, pair_decoder.placement());
  lone_decoder.set_display(DisplaySetup{display, placement});
  const double ipd = display.viewer().ipd_m;
  std::vector<Curve> curves = {{"one reference", "#d62728", {}}, {"two references", "#1f77b4", {}}};
  StereoFrame frame[1];
  double pair_s = 0, lone_s = 0;
  long frames = 0;
  for (int k = -4; k <= 4; ++k) {
    Pose head;
    head.p = display.nominal_eye() + display.screen().right * (k * ipd);
    const EyePair eyes = eyes_for_pose(display, head);
    for (int refs_used = 1; refs_used <= 2; ++refs_used) {
      Decoder& decoder = refs_used == 2 ? pair_decoder : lone_decoder;
      t = Clock::now();
      STEREOCAST_RETURN_IF_ERROR(decoder.render_eyes({&head, 1}, frame).front());
      (refs_used == 2 ? pair_s : lone_s) += seconds_since(t);
      frames += refs_used == 2;
      double worst = 99;
      for (int e = 0; e < 2; ++e) {
        const WarpedImage& eye = e ? frame[0].right : frame[0].left;
        const View desired =
            placement.view_to_scene(display.eye_view(e ? eyes.right : eyes.left).value());
        worst = std::min(worst, psnr(eye.colour, synth::render(scene, desired).colour));
        if (refs_used == 2 && (k == 0 || k == 2)) {
          const std::string stem = "eye_" + std::to_string(k) + (e ? "_right" : "_left");
          STEREOCAST_RETURN_IF_ERROR(write_image(in_dir(stem + ".png"), eye.colour));
          STEREOCAST_RETURN_IF_ERROR(write_image(in_dir(stem + "_holes.png"), hole_picture(eye)));
        }
      }
      curves[refs_used - 1].points.emplace_back(k, worst);
      if (refs_used == 2 && k == 0)
        STEREOCAST_RETURN_IF_ERROR(write_image(
            in_dir("anaglyph.png"), dubois_anaglyph(frame[0].left.colour, frame[0].right.colour)));
    }
  }
  std::ofstream(in_dir("psnr_vs_head.svg")) << svg_plot(curves) << '\n';
  std::ofstream html(in_dir("index.html"));
  const StageTimes& st = estimated.times;
  html << "<!doctype html><meta charset='utf-8'><title>stereocast report: " << scene_name
       << "</title>"
       << "<style>body{font-family:sans-serif;max-width:1000px;margin:auto}img{margin:2px}td,th{"
          "padding:2px 8px}</style>"
       << "<h1>stereocast report: scene '" << scene_name << "'</h1>"
       << "<h2>References and their generalized disparity</h2><img src='reference_left.png'><img "
          "src='reference_right.png'><br>"
       << "<img src='delta_left.png'><img src='delta_right.png'><p>δ: near is yellow, far is dark "
          "blue.</p>"
       << "<h2>The stream</h2><p>" << bytes.size()
       << " bytes for two 480x360 views (lossless texture, 16-bit δ); " << lone_bytes.size()
       << " for the left view alone.</p>"
       << "<h2>Synthesised eyes (two references, desktop monitor at 0.6 m)</h2>"
       << "<p>Head at the nominal position: left and right eye, and the anaglyph.</p><img "
          "src='eye_0_left.png'><img src='eye_0_right.png'><br><img src='anaglyph.png'>"
       << "<p>Head two IPDs to the right, with what no reference saw (holes, filled from the "
          "background side) in magenta:</p>"
       << "<img src='eye_2_left.png'><img src='eye_2_left_holes.png'>"
       << "<h2>Quality against head displacement</h2><p>PSNR of the worse eye against the rendered "
          "truth.</p>"
       << "<img src='psnr_vs_head.svg'><h2>Time per "
          "stage</h2><table><tr><th>stage</th><th>ms</th></tr>";
  const auto row = [&](const char* name, double s) {
    html << "<tr><td>" << name << "</td><td>" << 1000 * s << "</td></tr>";
  };
  html << "<tr><td colspan=2><i>encoder with δ estimated from the images</i></td></tr>";
  row("encode: features", st.features);
  row("encode: matching", st.matching);
  row("encode: densification", st.densification);
  row("encode: δ conversion", st.conversion);
  html << "<tr><td colspan=2><i>the stream (δ as rendered)</i></td></tr>";
  row("encode + stream writing, total", encode_s);
  row("stream reading + exposure fit (both streams)", decode_s);
  html << "<tr><td colspan=2><i>the receiver (Decoder, one thread), per stereo frame</i></td></tr>";
  row("both eyes from the left reference alone", lone_s / double(std::max(1L, frames)));
  row("both eyes from two references, composited, holes filled",
      pair_s / double(std::max(1L, frames)));
  html << "</table><p>stereocast " << STEREOCAST_VERSION << "</p>\n";
  if (!html) return Status(ErrorCode::kIoError, in_dir("index.html") + ": cannot write");
  std::printf("report: %s\n", in_dir("index.html").c_str());
  return Status::Ok();
}

}  // namespace
}  // namespace stereocast::report

int main(int argc, char** argv) {
  std::string scene = "boxes", out;
  CLI::App app{"stereocast-report: an HTML page with pictures and plots of the whole chain"};
  app.set_version_flag("--version", std::string("stereocast-report ") + STEREOCAST_VERSION);
  app.add_option("--scene", scene, "Synthetic scene")->capture_default_str();
  app.add_option("-o,--output", out, "Output directory (index.html and pictures)")->required();
  app.footer(
      "Example: stereocast-report --scene occluders -o out/report && xdg-open "
      "out/report/index.html");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 1, as documented.
    return app.exit(e) == 0 ? 0 : 1;
  }
  const stereocast::Status s = stereocast::report::run(scene, out);
  if (!s.ok()) {
    std::fprintf(stderr, "stereocast-report: %s\n", s.to_string().c_str());
    return 1;
  }
  return 0;
}
