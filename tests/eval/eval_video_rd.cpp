// Rate against synthesised-view quality for the stream's codings (issue "Broadcastable
// streams", item 7): the video profile (HEVC with temporal prediction, a random-access point
// every second), the same codec all intra, the JPEG intra profile, and the lossless stream as
// the ceiling. Each stream goes through the receiver (the Decoder, default synthesis) to
// cameras between and beside its references, and each synthesised view is compared with the
// true view there.
//
//   stereocast-eval-video-rd [DATA_DIR] [--size WxH] [--frames N] [--fps F] [--every K]
//       [--euroc-frames N] [--crf LIST] [--preset P] [--no-ssim] [--threads N] [--csv FILE] [--svg
//       FILE]
//   stereocast-eval-video-rd --plot CSV --svg FILE      (the figure again from a CSV)
//
// Sources (video_rd_sources.h): the photo-textured synthetic sequence with its exact δ (so the
// figures measure the coding, not δ estimation), and EuRoC's left camera with δ estimated by
// stereocast's encoder, rendered at the real right camera. Without DATA_DIR's photographs the
// program says so and exits 0.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "stereocast/bitstream.h"
#include "stereocast/decoder.h"
#include "stereocast/image_metrics.h"
#include "video_rd_metrics.h"
#include "video_rd_plot.h"
#include "video_rd_sources.h"

namespace stereocast::eval {
namespace {

struct Coding {
  std::string family;   // "video", "all-intra", "jpeg", "lossless", "video @ target"
  std::string setting;  // "CRF 27", "Q 90", "15.00 Mbit/s", ...
  StreamOptions options;
};

std::vector<Coding> codings_for(const Source& source, const Settings& settings) {
  std::vector<Coding> out;
  out.push_back({"lossless", "-", StreamOptions{}});
  for (const int q : {50, 75, 90, 95}) {
    StreamOptions o;
    o.texture = TextureCoding::kJpeg;
    o.jpeg_quality = q;
    out.push_back({"jpeg", "Q " + std::to_string(q), o});
  }
  const auto video = [&](double gop, double crf, double bitrate) {
    StreamOptions o;
    VideoOptions v;
    v.frame_rate = source.fps;
    v.gop_seconds = gop;
    v.quality = crf;
    v.bitrate = bitrate;
    v.preset = settings.preset;
    o.video = v;
    return o;
  };
  for (const double gop : {0.0, 1.0})
    for (const int crf : settings.crfs)
      out.push_back(
          {gop > 0 ? "video" : "all-intra", "CRF " + std::to_string(crf), video(gop, crf, 0)});
  if (source.target_rate > 0) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f Mbit/s", source.target_rate / 1e6);
    out.push_back({"video @ target", text, video(1.0, 28, source.target_rate)});
  }
  return out;
}

struct Measured {
  Coding coding;
  std::uint64_t bytes = 0, delta_bytes = 0;
  double mbps = 0, delta_share = 0;
  double psnr_between = 0, psnr_beside = 0, psnr_all = 0, ssim_all = 0;
  double texture_psnr = 0;  // the decoded references against the input, whole image
  DeltaError delta;
  double encode_s = 0, receive_s = 0;
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

Result<std::vector<std::uint8_t>> write_stream(const Source& source, const StreamOptions& o) {
  StreamWriter writer(o);
  for (const AccessUnit& unit : source.units) STEREOCAST_RETURN_IF_ERROR(writer.add(unit));
  std::vector<std::uint8_t> bytes = writer.finish();
  STEREOCAST_RETURN_IF_ERROR(writer.status());
  return bytes;
}

// Per-image PSNR and SSIM averaged (the usual video figure), between and beside separately.
struct QualitySums {
  double psnr[2] = {0, 0}, ssim = 0;
  int count[2] = {0, 0};
  void add(const ViewQuality& q, bool between) {
    psnr[between] += q.psnr, ssim += q.ssim, ++count[between];
  }
};

// The stream read twice in step: by a StreamReader for what each unit holds (δ bytes, the
// decoded δ), and by the Decoder for what a receiver shows.
Status receive(const Source& source, const std::vector<std::uint8_t>& bytes,
               const Settings& settings, Measured& m) {
  StreamReader reader;
  reader.push(bytes);
  reader.close();
  DecoderOptions options;
  options.threads = settings.threads;
  Decoder decoder(options);
  decoder.push(bytes);
  decoder.close();
  QualitySums sums;
  double texture_psnr = 0;
  int textures = 0;
  std::vector<View> views;
  for (const Target& t : source.targets) views.push_back(t.view);
  std::vector<WarpedImage> out(views.size());
  for (std::size_t f = 0; f < source.units.size(); ++f) {
    std::optional<DecodedUnit> unit = reader.next();
    STEREOCAST_ASSIGN_OR_RETURN(const bool current, decoder.next_unit());
    if (!unit || !current)
      return Status(ErrorCode::kCorruptStream, "unit " + std::to_string(f) + " did not decode");
    for (std::size_t v = 0; v < unit->unit.views.size(); ++v) {
      m.delta_bytes += unit->info.views[v].delta_bytes;
      m.delta.add(unit->unit.views[v].delta, source.units[f].views[v].delta, source.px_per_delta);
      texture_psnr += psnr(unit->unit.views[v].texture, source.units[f].views[v].texture);
      ++textures;
    }
    if (source.truth[f].empty()) continue;
    decoder.render(views, out);
    for (std::size_t t = 0; t < views.size(); ++t)
      sums.add(interior_quality(out[t].colour, source.truth[f][t], settings.ssim),
               source.targets[t].between);
  }
  if (!reader.errors().empty() || !decoder.take_errors().empty())
    return Status(ErrorCode::kCorruptStream, "the stream did not read back whole");
  const int all = sums.count[0] + sums.count[1];
  m.texture_psnr = texture_psnr / textures;
  m.psnr_beside = sums.count[0] ? sums.psnr[0] / sums.count[0] : NAN;
  m.psnr_between = sums.count[1] ? sums.psnr[1] / sums.count[1] : NAN;
  m.psnr_all = (sums.psnr[0] + sums.psnr[1]) / all;
  m.ssim_all = settings.ssim ? sums.ssim / all : NAN;
  return Status::Ok();
}

Result<Measured> measure(const Source& source, const Coding& coding, const Settings& settings) {
  Measured m;
  m.coding = coding;
  auto start = std::chrono::steady_clock::now();
  STEREOCAST_ASSIGN_OR_RETURN(const std::vector<std::uint8_t> bytes,
                              write_stream(source, coding.options));
  m.encode_s = seconds_since(start);
  start = std::chrono::steady_clock::now();
  STEREOCAST_RETURN_IF_ERROR(receive(source, bytes, settings, m));
  m.receive_s = seconds_since(start);
  m.bytes = bytes.size();
  m.mbps = 8.0 * double(bytes.size()) * source.fps / double(source.units.size()) / 1e6;
  m.delta_share = double(m.delta_bytes) / double(bytes.size());
  return m;
}

std::string cell(double v, const char* format = "%.2f") {
  if (std::isnan(v)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

void print_header() {
  std::printf(
      "| source | coding | setting | Mbit/s | δ share | PSNR between | PSNR beside | PSNR all "
      "| SSIM all | texture PSNR | mean abs Δδ px | max abs Δδ px | encode s | receive s |\n"
      "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
}

void print_row(const Source& s, const Measured& m) {
  std::printf("| %s | %s | %s | %s | %s%% | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
              s.name.c_str(), m.coding.family.c_str(), m.coding.setting.c_str(),
              cell(m.mbps, "%.3f").c_str(), cell(100 * m.delta_share, "%.1f").c_str(),
              cell(m.psnr_between).c_str(), cell(m.psnr_beside).c_str(), cell(m.psnr_all).c_str(),
              cell(m.ssim_all, "%.4f").c_str(), cell(m.texture_psnr).c_str(),
              cell(m.delta.mean_px(), "%.3f").c_str(), cell(m.delta.max_px, "%.2f").c_str(),
              cell(m.encode_s, "%.1f").c_str(), cell(m.receive_s, "%.1f").c_str());
  std::fflush(stdout);
}

void write_csv_row(std::ofstream& csv, const Source& s, const Measured& m) {
  csv << s.name << ',' << m.coding.family << ',' << m.coding.setting << ',' << s.units.size() << ','
      << s.width << ',' << s.height << ',' << s.fps << ',' << m.bytes << ',' << m.delta_bytes << ','
      << m.mbps << ',' << m.delta_share << ',' << m.psnr_between << ',' << m.psnr_beside << ','
      << m.psnr_all << ',' << m.ssim_all << ',' << m.texture_psnr << ',' << m.delta.mean_px() << ','
      << m.delta.max_px << ',' << m.delta.lost << ',' << m.encode_s << ',' << m.receive_s << '\n';
}

std::vector<RatePoint> curve(const std::vector<Measured>& all, const std::string& family,
                             bool ssim = false) {
  std::vector<RatePoint> points;
  for (const Measured& m : all)
    if (m.coding.family == family) points.push_back({m.mbps, ssim ? m.ssim_all : m.psnr_all});
  return points;
}

std::string percent(const std::optional<double>& v) {
  return v ? cell(*v, "%+.1f") + "%" : std::string("n/a (curves do not overlap)");
}

// BD-rates and, where the source has one, the target.
void print_summary(const Source& s, const std::vector<Measured>& all, const Settings& settings) {
  const auto video = curve(all, "video"), intra = curve(all, "all-intra"),
             jpeg = curve(all, "jpeg");
  const std::optional<double> vs_intra = bd_rate(intra, video);
  if (!s.note.empty()) std::printf("\n%s: %s", s.name.c_str(), s.note.c_str());
  std::printf("\n%s: BD-rate (classic cubic fit of log rate in PSNR all, VCEG-M33):\n",
              s.name.c_str());
  std::printf("  video vs all-intra: %s\n  video vs JPEG: %s\n  all-intra vs JPEG: %s\n",
              percent(vs_intra).c_str(), percent(bd_rate(jpeg, video)).c_str(),
              percent(bd_rate(jpeg, intra)).c_str());
  if (settings.ssim) {
    // Rate against SSIM in dB (−10·log10(1 − SSIM)), the same fit.
    const auto db = [](std::vector<RatePoint> c) {
      for (RatePoint& p : c) p.quality = -10 * std::log10(std::max(1e-9, 1 - p.quality));
      return c;
    };
    std::printf(
        "  on SSIM (dB): video vs all-intra %s, video vs JPEG %s\n",
        percent(bd_rate(db(curve(all, "all-intra", true)), db(curve(all, "video", true)))).c_str(),
        percent(bd_rate(db(curve(all, "jpeg", true)), db(curve(all, "video", true)))).c_str());
  }
  const auto lossless = std::find_if(
      all.begin(), all.end(), [](const Measured& m) { return m.coding.family == "lossless"; });
  const auto target = std::find_if(all.begin(), all.end(), [](const Measured& m) {
    return m.coding.family == "video @ target";
  });
  if (lossless == all.end() || target == all.end()) return;
  const double loss = lossless->psnr_all - target->psnr_all;
  const auto holds = [](bool ok) { return ok ? "holds" : "does NOT hold"; };
  std::printf(
      "%s: the issue's target (%s; at 1080p30 stereo: 15 Mbit/s; scaled by pixels x fps here):\n"
      "  rate %.2f Mbit/s <= %.2f: %s\n"
      "  synthesised views %.2f dB below the lossless stream (<= 1 dB): %s\n"
      "  δ %.1f%% of the bits (<= 25%%): %s\n"
      "  BD-rate video vs all-intra %s (<= -50%%): %s\n",
      s.name.c_str(), target->coding.setting.c_str(), target->mbps, s.target_rate / 1e6,
      holds(target->mbps <= s.target_rate / 1e6 * 1.0), loss, holds(loss <= 1),
      100 * target->delta_share, holds(target->delta_share <= 0.25), percent(vs_intra).c_str(),
      holds(vs_intra && *vs_intra <= -50));
  if (const auto q = quality_at_rate(video, s.target_rate / 1e6))
    std::printf(
        "  (on the CRF curve, interpolated: %.2f dB at %.2f Mbit/s, %.2f dB below lossless)\n", *q,
        s.target_rate / 1e6, lossless->psnr_all - *q);
}

PlotPanel panel_of(const Source& s, const std::vector<Measured>& all) {
  std::vector<PlotRow> rows;
  for (const Measured& m : all) rows.push_back({m.coding.family, {m.mbps, m.psnr_all}});
  return coding_panel(s.name + " (" + std::to_string(s.width) + "x" + std::to_string(s.height) +
                          ", " + std::to_string(s.units.size()) + " frames)",
                      rows);
}

constexpr const char* kXLabel = "total Mbit/s (log)";
constexpr const char* kYLabel = "synthesised-view PSNR, interior, dB";

// --plot CSV: the figure again from an earlier run's CSV.
int replot(const Settings& settings) {
  const std::optional<std::vector<PlotPanel>> panels = panels_from_csv(settings.plot_from);
  if (!panels || settings.svg.empty() || !write_rd_svg(settings.svg, *panels, kXLabel, kYLabel)) {
    std::fprintf(stderr, "stereocast-eval-video-rd: cannot plot %s into '%s'\n",
                 settings.plot_from.c_str(), settings.svg.c_str());
    return 1;
  }
  return 0;
}

int run(const Settings& settings) {
  std::vector<Source> sources;
  if (settings.frames > 0) {
    Result<Source> photo = photo_source(settings);
    if (!photo.ok()) {
      std::fprintf(stderr, "stereocast-eval-video-rd: %s\n", photo.status().to_string().c_str());
      return 1;
    }
    sources.push_back(std::move(*photo));
  }
  if (settings.euroc_frames > 0) {
    Result<Source> euroc = euroc_source(settings);
    if (!euroc.ok()) {
      std::fprintf(stderr, "stereocast-eval-video-rd: %s\n", euroc.status().to_string().c_str());
      return 1;
    }
    sources.push_back(std::move(*euroc));
  }
  std::ofstream csv;
  if (!settings.csv.empty()) {
    csv.open(settings.csv, std::ios::binary);
    csv << "source,coding,setting,frames,width,height,fps,bytes,delta_bytes,mbps,delta_share,"
           "psnr_between,psnr_beside,psnr_all,ssim_all,texture_psnr,delta_mean_px,delta_max_px,"
           "delta_lost,"
           "encode_s,receive_s\n";
  }
  std::vector<PlotPanel> panels;
  std::vector<std::vector<Measured>> results(sources.size());
  print_header();
  for (std::size_t i = 0; i < sources.size(); ++i) {
    for (const Coding& coding : codings_for(sources[i], settings)) {
      Result<Measured> m = measure(sources[i], coding, settings);
      if (!m.ok()) {
        std::fprintf(stderr, "stereocast-eval-video-rd: %s, %s %s: %s\n", sources[i].name.c_str(),
                     coding.family.c_str(), coding.setting.c_str(), m.status().to_string().c_str());
        return 1;
      }
      print_row(sources[i], *m);
      if (csv.is_open()) write_csv_row(csv, sources[i], *m);
      results[i].push_back(std::move(*m));
    }
    panels.push_back(panel_of(sources[i], results[i]));
  }
  for (std::size_t i = 0; i < sources.size(); ++i) print_summary(sources[i], results[i], settings);
  if (csv.is_open() && !csv.flush()) {
    std::fprintf(stderr, "stereocast-eval-video-rd: cannot write %s\n", settings.csv.c_str());
    return 1;
  }
  if (!settings.svg.empty() && !write_rd_svg(settings.svg, panels, "total Mbit/s (log)",
                                             "synthesised-view PSNR, interior, dB")) {
    std::fprintf(stderr, "stereocast-eval-video-rd: cannot write %s\n", settings.svg.c_str());
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace stereocast::eval

int main(int argc, char** argv) {
  using namespace stereocast::eval;
  const std::optional<Settings> settings = parse_settings(argc, argv);
  if (!settings) return 2;
  if (!settings->plot_from.empty()) return replot(*settings);
  if (!std::filesystem::exists(settings->data + "/middlebury2003/cones/im2.png")) {
    std::printf("stereocast-eval-video-rd: no data in %s: skipped\n", settings->data.c_str());
    return 0;
  }
  return run(*settings);
}
