// Synthesised views against real held-out cameras (../shared/data): the whole chain —
// stereocast's encoder, a lossless stream, the receiver — decodes the photographed pair at
// the camera between them and is compared with that camera's photograph.
//
//   stereocast-eval-views DATA_DIR
//
// For each case it reports PSNR and SSIM over the whole image and over the interior (a
// 16 px border removed), for: stereocast (own encoder); the same stream decoded by a naive
// decoder (nearest-pixel splats with a Z-buffer from both references, then OpenCV's Telea
// inpainting); and, for Cones, a stream encoded from the ground-truth disparity, decoded by
// both.
//   Cones:   im2 + im6 -> im4 (α = 0.5)         cameras f = 450, centres (0,0,0), (1,0,0)
//   Tsukuba: view1 + view5 -> view2, 3, 4       cameras f = 384, centres (0,0,0), (1,0,0)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "ssim.h"
#include "stereocast/bitstream.h"
#include "stereocast/composite.h"
#include "stereocast/decoder.h"
#include "stereocast/encoder.h"
#include "stereocast/image_io.h"
#include "stereocast/occlusion_layer.h"
#include "stereocast/unit_references.h"

namespace stereocast {
namespace {

constexpr int kBorder = 16;

cv::Mat as_mat(const Image& image) {
  return cv::Mat(image.height(), image.width(), CV_8UC3, const_cast<std::uint8_t*>(image.data()));
}

struct Quality {
  double psnr = 0, ssim = 0, psnr_interior = 0, ssim_interior = 0;
};

// PSNR and mean SSIM (ssim.h) over the three channels, on the whole image and its interior
// (the SSIM map of the whole image, averaged over the interior).
Quality measure(const Image& test, const Image& truth) {
  cv::Mat a, b;
  as_mat(test).convertTo(a, CV_64F);
  as_mat(truth).convertTo(b, CV_64F);
  const cv::Mat map = eval::ssim_map(a, b);
  const auto psnr_of = [](const cv::Mat& x, const cv::Mat& y) {
    const double mse = cv::norm(x, y, cv::NORM_L2SQR) / double(x.total() * x.channels());
    return mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : 99.0;
  };
  const cv::Rect inner(kBorder, kBorder, a.cols - 2 * kBorder, a.rows - 2 * kBorder);
  return {psnr_of(a, b), eval::mean_of_channels(map), psnr_of(a(inner), b(inner)),
          eval::mean_of_channels(map(inner))};
}

struct Pair {
  Image left, right;
  std::optional<DeltaMap> delta_left, delta_right;  // ground truth, when used
  RigCamera left_camera, right_camera;
};

// Encoded and written as a lossless stream: what a receiver gets; with `layers`, with the
// views' occlusion layers.
Result<std::vector<std::uint8_t>> broadcast(
    const Pair& pair, EncodeDiagnostics& diagnostics,
    const std::optional<OcclusionLayerOptions>& layers = std::nullopt) {
  ViewInput left{pair.left_camera, pair.left, pair.delta_left};
  ViewInput right{pair.right_camera, pair.right, pair.delta_right};
  STEREOCAST_ASSIGN_OR_RETURN(std::vector<ReferenceView> views,
                              encode_frame(left, right, EncoderOptions{}, &diagnostics));
  AccessUnit unit;
  unit.views = std::move(views);
  if (layers) STEREOCAST_RETURN_IF_ERROR(add_occlusion_layers(unit, *layers));
  StreamWriter writer{StreamOptions{}};
  STEREOCAST_RETURN_IF_ERROR(writer.add(unit));
  return writer.finish();
}

// The stream's references, for the naive decoder and the diagnostics (which take the
// synthesis apart stage by stage).
Result<UnitReferences> references_of(const std::vector<std::uint8_t>& bytes) {
  STEREOCAST_ASSIGN_OR_RETURN(DecodedStream stream, read_stream(bytes));
  if (stream.units.size() != 1 || !stream.errors.empty())
    return Status(ErrorCode::kCorruptStream, "the stream did not read back whole");
  return prepare_references(std::move(stream.units.front()));
}

// What a receiver shows: the stream through the Decoder, as stereocast-dec decodes it (with
// which pixels no warp covered).
Result<WarpedImage> decoded(const std::vector<std::uint8_t>& bytes, const View& desired,
                            const SynthesisOptions& synthesis) {
  DecoderOptions options;
  options.synthesis = synthesis;
  STEREOCAST_ASSIGN_OR_RETURN(Decoder decoder, Decoder::of_whole_stream(bytes, options));
  const View views[] = {desired};
  WarpedImage out[1];
  decoder.render(views, out);
  return std::move(out[0]);
}

Result<Image> decoded_view(const std::vector<std::uint8_t>& bytes, const View& desired,
                           const SynthesisOptions& synthesis) {
  STEREOCAST_ASSIGN_OR_RETURN(WarpedImage out, decoded(bytes, desired, synthesis));
  return std::move(out.colour);
}

WarpedImage synthesized(const UnitReferences& refs, const View& desired, SynthesisOptions options) {
  std::vector<const Reference*> ptrs;
  for (const Reference& r : refs.references) ptrs.push_back(&r);
  WarpedImage out;
  SynthesisScratch scratch;
  synthesize_view(ptrs, desired, options, out, scratch);
  return out;
}

// The share of the interior's squared error in the pixels no forward warp covered.
void report_holes(const WarpedImage& out, const Image& truth) {
  double sse_holes = 0, sse = 0;
  long n_holes = 0, n = 0;
  for (int y = kBorder; y < truth.height() - kBorder; ++y)
    for (int x = kBorder; x < truth.width() - kBorder; ++x)
      for (int c = 0; c < 3; ++c) {
        const double e = std::pow(double(out.colour.at(x, y, c)) - truth.at(x, y, c), 2);
        sse += e, ++n;
        if (out.holes.at(x, y)) sse_holes += e, ++n_holes;
      }
  std::fprintf(stderr, "  holes %.2f%% of the interior, %.1f%% of its squared error\n",
               100.0 * double(n_holes) / double(n), 100.0 * sse_holes / sse);
}

// The synthesised view, each reference's texture and its δ (scaled to the map's maximum).
void dump(const std::string& stem, const WarpedImage& out, const UnitReferences& refs) {
  (void)write_image(stem + "_synth.png", out.colour);
  for (std::size_t i = 0; i < refs.references.size(); ++i) {
    const Reference& r = refs.references[i];
    const std::string name = stem + "_ref" + std::to_string(i);
    (void)write_image(name + ".png", r.colour());
    float top = 0;
    for (std::size_t k = 0; k < r.delta().size(); ++k) top = std::max(top, r.delta().data()[k]);
    Image picture(r.delta().width(), r.delta().height(), 3);
    for (std::size_t k = 0; k < r.delta().size(); ++k)
      for (std::size_t c = 0; c < 3; ++c)
        picture.data()[3 * k + c] =
            std::uint8_t(std::clamp(255.0f * r.delta().data()[k] / top, 0.0f, 255.0f));
    (void)write_image(name + "_delta.png", picture);
  }
}

// With STEREOCAST_EVAL_DIAGNOSTICS set: on stderr, the interior PSNR with the synthesis
// stages turned off one at a time, the exposure fits and the share of the error in holes;
// with STEREOCAST_EVAL_DUMP=DIR also the images (dump) in DIR.
void diagnose(const char* scene, const std::string& file, const UnitReferences& refs,
              const View& desired, const Image& truth) {
  if (!std::getenv("STEREOCAST_EVAL_DIAGNOSTICS")) return;
  const auto interior = [&](const SynthesisOptions& o) {
    return measure(synthesized(refs, desired, o).colour, truth).psnr_interior;
  };
  SynthesisOptions full;
  full.exposure = refs.exposure;
  SynthesisOptions forward = full, no_exposure = full, refined = full, no_trust = full;
  forward.fetch = ColourFetch::kForwardWarp;
  no_exposure.exposure.clear();
  refined.refinement.range_px = 2;
  no_trust.trust_nearest = false;
  std::fprintf(
      stderr,
      "%s %s: default %.2f; forward colours %.2f; without exposure %.2f; without trusting the "
      "nearest %.2f; with δ' refinement %.2f\n",
      scene, file.c_str(), interior(full), interior(forward), interior(no_exposure),
      interior(no_trust), interior(refined));
  for (const ExposureCorrection& e : refs.exposure)
    std::fprintf(stderr, "  exposure (%ld samples): gain %.3f %.3f %.3f, offset %.2f %.2f %.2f\n",
                 e.samples, e.gain[0], e.gain[1], e.gain[2], e.offset[0], e.offset[1], e.offset[2]);
  const WarpedImage out = synthesized(refs, desired, full);
  report_holes(out, truth);
  if (const char* dir = std::getenv("STEREOCAST_EVAL_DUMP"))
    dump(std::string(dir) + "/" + scene + "_" + file, out, refs);
}

// Nearest-pixel splats with a Z-buffer from every reference, then inpainting.
Image naive_view(const UnitReferences& refs, const View& desired) {
  WarpedImage out = warp_reference_zbuffer(refs.references[0], desired);
  for (std::size_t i = 1; i < refs.references.size(); ++i) {
    const WarpedImage next = warp_reference_zbuffer(refs.references[i], desired);
    for (int y = 0; y < desired.height(); ++y)
      for (int x = 0; x < desired.width(); ++x)
        if (!next.holes.at(x, y) &&
            (out.holes.at(x, y) || next.delta.at(x, y) > out.delta.at(x, y))) {
          for (int c = 0; c < 3; ++c) out.colour.at(x, y, c) = next.colour.at(x, y, c);
          out.delta.at(x, y) = next.delta.at(x, y);
          out.holes.at(x, y) = 0;
        }
  }
  cv::Mat mask(desired.height(), desired.width(), CV_8U, out.holes.data()), inpainted;
  cv::inpaint(as_mat(out.colour), mask, inpainted, 3, cv::INPAINT_TELEA);
  Image result(desired.width(), desired.height(), 3);
  std::memcpy(result.data(), inpainted.data, result.size());
  return result;
}

RigCamera camera_at(const std::string& name, int w, int h, double x) {
  RigCamera c = default_left_camera(w, h);
  c.name = name;
  c.view = View::pinhole(w, h, w, {x, 0, 0}).value();
  return c;
}

void print_row(const char* scene, const char* target, const char* method, const Quality& q) {
  std::printf("| %s | %s | %s | %.2f | %.4f | %.2f | %.4f |\n", scene, target, method, q.psnr,
              q.ssim, q.psnr_interior, q.ssim_interior);
}

// With STEREOCAST_EVAL_CONFIGURATIONS set, the table also has these receiver configurations
// (what each costs is in bench_warp's table).
std::vector<std::pair<std::string, SynthesisOptions>> other_configurations() {
  SynthesisOptions splats, splats_forward, facets_forward, splats_fill;
  splats.warp.reconstruction = Reconstruction::kSplats;
  splats_forward = splats;
  splats_forward.fetch = ColourFetch::kForwardWarp;
  facets_forward.fetch = ColourFetch::kForwardWarp;
  splats_fill = splats;
  splats_fill.blend_references = false;
  SynthesisOptions facets_bilinear, splats_bilinear = splats,
                                    real_time_bilinear = real_time_synthesis();
  facets_bilinear.fetch = splats_bilinear.fetch = real_time_bilinear.fetch =
      ColourFetch::kBackwardBilinear;
  return {{"facets, bilinear read-back, blended", facets_bilinear},
          {"splats, bilinear read-back, blended", splats_bilinear},
          {"real-time configuration with bilinear read-back", real_time_bilinear},
          {"splats, bicubic read-back, blended", splats},
          {"splats, forward colours, blended", splats_forward},
          {"facets, forward colours, blended", facets_forward},
          {"splats, bicubic read-back, second reference filling only", splats_fill}};
}

// Evaluates one pair at the held-out views, by stereocast and by the naive decoder; `label`
// names the stream in the table.
Status evaluate(const char* scene, const char* label, const Pair& pair,
                const std::vector<std::pair<std::string, double>>& targets,
                const std::string& dir) {
  EncodeDiagnostics diagnostics;
  STEREOCAST_ASSIGN_OR_RETURN(const std::vector<std::uint8_t> bytes, broadcast(pair, diagnostics));
  STEREOCAST_ASSIGN_OR_RETURN(const UnitReferences refs, references_of(bytes));
  for (const auto& [file, alpha] : targets) {
    STEREOCAST_ASSIGN_OR_RETURN(const Image truth, read_image(dir + "/" + file));
    const View desired =
        View::pinhole(truth.width(), truth.height(), truth.width(), {alpha, 0, 0}).value();
    STEREOCAST_ASSIGN_OR_RETURN(const Image best, decoded_view(bytes, desired, {}));
    print_row(scene, file.c_str(), label, measure(best, truth));
    STEREOCAST_ASSIGN_OR_RETURN(const Image live,
                                decoded_view(bytes, desired, real_time_synthesis()));
    print_row(scene, file.c_str(), (std::string(label) + ", real-time configuration").c_str(),
              measure(live, truth));
    if (std::getenv("STEREOCAST_EVAL_CONFIGURATIONS"))
      for (const auto& [name, synthesis] : other_configurations()) {
        STEREOCAST_ASSIGN_OR_RETURN(const Image other, decoded_view(bytes, desired, synthesis));
        print_row(scene, file.c_str(), (std::string(label) + ", " + name).c_str(),
                  measure(other, truth));
      }
    diagnose(scene, file, refs, desired, truth);
    print_row(scene, file.c_str(), "naive decoder, same stream",
              measure(naive_view(refs, desired), truth));
  }
  return Status::Ok();
}

// PSNR over the interior pixels where `mask` is `inside` (1: the disocclusions).
double masked_psnr(const Image& test, const Image& truth, const Mask& mask, bool inside) {
  double sse = 0;
  long n = 0;
  for (int y = kBorder; y < truth.height() - kBorder; ++y)
    for (int x = kBorder; x < truth.width() - kBorder; ++x) {
      if (bool(mask.at(x, y)) != inside) continue;
      for (int c = 0; c < 3; ++c) sse += std::pow(double(test.at(x, y, c)) - truth.at(x, y, c), 2);
      n += 3;
    }
  return sse > 0 ? 10 * std::log10(255.0 * 255.0 * double(n) / sse) : 99.0;
}

// Cameras beyond the pair (extrapolation, where disocclusions are widest): the default
// receiver from the stream without layers and with each kind of occlusion layer, PSNR also
// over the pixels no warp covered without layers and over the rest.
Status evaluate_beyond(const char* scene, const Pair& pair,
                       const std::vector<std::pair<std::string, double>>& targets,
                       const std::string& dir) {
  EncodeDiagnostics diagnostics;
  OcclusionLayerOptions seen;
  seen.inpaint = false;
  const std::pair<const char*, std::optional<OcclusionLayerOptions>> streams[] = {
      {"no layer", std::nullopt},
      {"layers seen", seen},
      {"layers inpainted", OcclusionLayerOptions{}}};
  std::vector<std::vector<std::uint8_t>> bytes;
  for (const auto& [name, layers] : streams) {
    STEREOCAST_ASSIGN_OR_RETURN(std::vector<std::uint8_t> b, broadcast(pair, diagnostics, layers));
    bytes.push_back(std::move(b));
  }
  for (const auto& [file, alpha] : targets) {
    STEREOCAST_ASSIGN_OR_RETURN(const Image truth, read_image(dir + "/" + file));
    const View desired =
        View::pinhole(truth.width(), truth.height(), truth.width(), {alpha, 0, 0}).value();
    Mask holes;
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      STEREOCAST_ASSIGN_OR_RETURN(const WarpedImage out, decoded(bytes[i], desired, {}));
      if (i == 0) holes = out.holes;
      const Quality q = measure(out.colour, truth);
      std::printf("| %s | %s | %s | %zu | %.2f | %.4f | %.2f | %.4f | %.2f | %.2f |\n", scene,
                  file.c_str(), streams[i].first, bytes[i].size(), q.psnr, q.ssim, q.psnr_interior,
                  q.ssim_interior, masked_psnr(out.colour, truth, holes, true),
                  masked_psnr(out.colour, truth, holes, false));
    }
  }
  return Status::Ok();
}

Result<Pair> load_pair(const std::string& dir, const std::string& left, const std::string& right) {
  STEREOCAST_ASSIGN_OR_RETURN(Image l, read_image(dir + "/" + left));
  STEREOCAST_ASSIGN_OR_RETURN(Image r, read_image(dir + "/" + right));
  const int w = l.width(), h = l.height();
  return Pair{
      l, r, std::nullopt, std::nullopt, camera_at("left", w, h, 0), camera_at("right", w, h, 1)};
}

Status with_ground_truth(Pair& pair, const std::string& dir) {
  for (auto [file, camera, out] :
       {std::tuple{"disp2.pgm", &pair.left_camera, &pair.delta_left},
        std::tuple{"disp6.pgm", &pair.right_camera, &pair.delta_right}}) {
    STEREOCAST_ASSIGN_OR_RETURN(Plane<float> raw, read_scalar_map(dir + "/" + file));
    STEREOCAST_ASSIGN_OR_RETURN(DeltaMap delta,
                                delta_from_disparity_map(camera->view, raw, 1.0, 4.0, 0.0f));
    fill_unknown_from_background(delta);
    *out = delta;
  }
  return Status::Ok();
}

}  // namespace
}  // namespace stereocast

int main(int argc, char** argv) {
  using namespace stereocast;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DATA_DIR\n", argv[0]);
    return 2;
  }
  const std::string data = argv[1];
  if (!std::filesystem::exists(data + "/middlebury2003/cones/im4.png")) {
    std::printf("stereocast-eval-views: no data in %s: skipped\n", data.c_str());
    return 0;
  }
  std::printf(
      "| scene | held-out view | method | PSNR | SSIM | PSNR interior | SSIM interior |\n"
      "|---|---|---|---|---|---|---|\n");
  const std::string cones = data + "/middlebury2003/cones", tsukuba = data + "/tsukuba";
  Result<Pair> pair = load_pair(cones, "im2.png", "im6.png");
  Status s =
      pair.ok() ? evaluate("Cones", "stereocast", *pair, {{"im4.png", 0.5}}, cones) : pair.status();
  if (s.ok()) s = with_ground_truth(*pair, cones);
  if (s.ok())
    s = evaluate("Cones", "stereocast, ground-truth disparity", *pair, {{"im4.png", 0.5}}, cones);
  Result<Pair> tsu = load_pair(tsukuba, "view1.png", "view5.png");
  if (s.ok())
    s = tsu.ok() ? evaluate("Tsukuba", "stereocast", *tsu,
                            {{"view2.png", 0.25}, {"view3.png", 0.5}, {"view4.png", 0.75}}, tsukuba)
                 : tsu.status();
  // Beyond the pair: Tsukuba view2 + view3 (now at 0 and 1) -> view1, view4, view5; Cones
  // im2 + im4 -> im6.
  if (s.ok())
    std::printf(
        "\nCameras beyond the pair (the default receiver; PSNR also over the interior pixels "
        "that no warp covers without layers, and over the rest):\n\n"
        "| scene | camera | stream | bytes | PSNR | SSIM | PSNR interior | SSIM interior | "
        "PSNR disoccluded | PSNR rest |\n|---|---|---|---|---|---|---|---|---|---|\n");
  Result<Pair> inner_tsukuba = load_pair(tsukuba, "view2.png", "view3.png");
  if (s.ok())
    s = inner_tsukuba.ok()
            ? evaluate_beyond("Tsukuba", *inner_tsukuba,
                              {{"view1.png", -1.0}, {"view4.png", 2.0}, {"view5.png", 3.0}},
                              tsukuba)
            : inner_tsukuba.status();
  Result<Pair> inner_cones = load_pair(cones, "im2.png", "im4.png");
  if (s.ok())
    s = inner_cones.ok() ? evaluate_beyond("Cones", *inner_cones, {{"im6.png", 2.0}}, cones)
                         : inner_cones.status();
  if (!s.ok()) {
    std::fprintf(stderr, "stereocast-eval-views: %s\n", s.to_string().c_str());
    return 1;
  }
  return 0;
}
