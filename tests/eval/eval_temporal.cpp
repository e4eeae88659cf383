// Temporal stability of δ (the issue "Encoder for real programmes", item 3): the encoder frame
// by frame from scratch (encode_frame) against SequenceEncoder, which keeps δ where the images
// have not changed.
//
//   stereocast-eval-temporal [--size WxH] [--frames N] [--euroc DIR] [--euroc-frames N]
//                            [--require]
//
// --require: exit 1 unless, on the synthetic sequence, SequenceEncoder's temporal noise is at
// most a quarter of the from-scratch figure and its bad-1 at most 0.5 points above it.
//
// Synthetic: the moving boxes before a static rig, exact δ known. The temporal noise is the
// mean |ΔD| in pixels of disparity between consecutive frames over the left view's pixels that
// show the static background in both frames, to both cameras (exact δ and colour unchanged,
// and the point seen unchanged by the right view: the true answer is 0);
// accuracy per frame is the mean |D − D_true| and bad-1 (% off by more than 1 px) over all
// pixels. EuRoC (a real stereo video from a moving drone, lens distortion undone by the
// encoder): the same noise figure over the pixels whose undistorted left image is unchanged
// between frames within 1 grey level over 5x5 (a moving camera leaves few), and the share kept.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "stereocast/image_io.h"
#include "stereocast/rig_file.h"
#include "stereocast/sequence_encoder.h"
#include "stereocast/synth_sequence.h"

namespace {

using namespace stereocast;

double disparity_scale(const View& view, double baseline) { return baseline / norm(view.U()); }

struct Row {
  double noise = 0;  // mean |ΔD| px over static pixels
  double error = 0, bad1 = 0;
  double kept = 0;
};

struct Run {
  std::vector<std::vector<ReferenceView>> frames;
  std::vector<double> kept;
};

template <typename Frame>
Run encode_all(int frames, bool temporal, Frame&& frame_input) {
  Run run;
  SequenceEncoder sequence;
  for (int f = 0; f < frames; ++f) {
    const auto [left, right] = frame_input(f);
    Result<std::vector<ReferenceView>> v =
        temporal ? sequence.encode(left, right) : encode_frame(left, right, EncoderOptions{});
    if (!v.ok()) {
      std::fprintf(stderr, "eval-temporal: frame %d: %s\n", f, v.status().to_string().c_str());
      std::exit(1);
    }
    run.frames.push_back(std::move(v).value());
    run.kept.push_back(temporal ? sequence.kept_fraction() : 0);
  }
  return run;
}

int parse_size(const std::string& s, int& w, int& h) {
  return std::sscanf(s.c_str(), "%dx%d", &w, &h) == 2 && w >= 64 && h >= 64 ? 0 : 1;
}

// Returns {temporal noise, bad-1} of from scratch, then of SequenceEncoder.
std::vector<std::pair<double, double>> synthetic(int width, int height, int frames) {
  std::vector<std::pair<double, double>> figures;
  const synth::Sequence seq = synth::make_sequence("boxes", {}).value();
  const synth::Rig rig = synth::default_rig(seq.scene, width, height);
  const double baseline = norm(rig.right.C() - rig.left.C());
  std::vector<synth::Rendering> left_truth, right_truth;
  for (int f = 0; f < frames; ++f) {
    const synth::Scene scene = synth::scene_at(seq, f);
    left_truth.push_back(synth::render(scene, rig.left));
    right_truth.push_back(synth::render(scene, rig.right));
  }
  const auto input = [&](int f) {
    const RigCamera l{"left", rig.left, {}, {}}, r{"right", rig.right, {}, {}};
    return std::pair{ViewInput{l, left_truth[f].colour, {}},
                     std::optional<ViewInput>(ViewInput{r, right_truth[f].colour, {}})};
  };
  const double k = disparity_scale(rig.left, baseline);
  // Pixel i of the left view shows the static background in both frames f−1 and f: its exact
  // δ and colour are unchanged, and the point is seen, unchanged, by the right view too (not
  // occluded there in either frame): the true change of its disparity is 0.
  const auto same_colour = [](const Image& a, const Image& b, std::size_t i) {
    return a.data()[3 * i] == b.data()[3 * i] && a.data()[3 * i + 1] == b.data()[3 * i + 1] &&
           a.data()[3 * i + 2] == b.data()[3 * i + 2];
  };
  const auto shows_static_background = [&](int f, std::size_t i) {
    const DeltaMap& d1 = left_truth[f].delta;
    if (!is_known_delta(d1.data()[i]) || d1.data()[i] != left_truth[f - 1].delta.data()[i] ||
        !same_colour(left_truth[f].colour, left_truth[f - 1].colour, i))
      return false;
    const int x = static_cast<int>(i % std::size_t(width)),
              y = static_cast<int>(i / std::size_t(width));
    const View::Projection p = rig.right.project(rig.left.point_at(x, y, d1.data()[i]));
    const int rx = static_cast<int>(std::lround(p.x)), ry = static_cast<int>(std::lround(p.y));
    if (!p.in_front || rx < 0 || ry < 0 || rx >= width || ry >= height) return false;
    const std::size_t j = std::size_t(ry) * std::size_t(width) + std::size_t(rx);
    for (int g : {f - 1, f})
      if (!(std::abs(right_truth[g].delta.data()[j] - p.delta) <= 1e-3 * p.delta)) return false;
    return same_colour(right_truth[f].colour, right_truth[f - 1].colour, j);
  };
  std::printf("Synthetic boxes %dx%d, %d frames, static rig (left view)\n", width, height, frames);
  std::printf(
      "| encoder | temporal noise, mean |dD| px (truth 0) | mean |D - D_true| px | bad-1 %% | δ "
      "kept %% |\n|---|---|---|---|---|\n");
  for (const bool temporal : {false, true}) {
    const Run run = encode_all(frames, temporal, input);
    double noise = 0, error = 0, bad = 0, kept = 0;
    long static_pixels = 0, pixels = 0;
    for (int f = 0; f < frames; ++f) {
      const DeltaMap& est = run.frames[f][0].delta;
      const DeltaMap& truth = left_truth[f].delta;
      for (std::size_t i = 0; i < est.size(); ++i) {
        if (!is_known_delta(truth.data()[i])) continue;
        const double e = std::abs(double(est.data()[i]) - truth.data()[i]) * k;
        error += e;
        bad += e > 1.0;
        ++pixels;
      }
      if (f == 0) continue;
      kept += run.kept[f];
      const DeltaMap& before = run.frames[f - 1][0].delta;
      for (std::size_t i = 0; i < est.size(); ++i) {
        if (!shows_static_background(f, i)) continue;
        noise += std::abs(double(est.data()[i]) - before.data()[i]) * k;
        ++static_pixels;
      }
    }
    const double mean_noise = noise / double(std::max(static_pixels, 1L));
    const double bad1 = 100.0 * bad / double(pixels);
    std::printf("| %s | %.4f | %.3f | %.2f | %.1f |\n",
                temporal ? "SequenceEncoder" : "encode_frame (from scratch)", mean_noise,
                error / double(pixels), bad1, 100.0 * kept / std::max(frames - 1, 1));
    figures.emplace_back(mean_noise, bad1);
  }
  return figures;
}

void euroc(const std::string& dir, int frames) {
  Result<std::vector<RigCamera>> rig = read_rig_file(dir + "/rig.json");
  if (!rig.ok() || rig->size() != 2) {
    std::fprintf(stderr, "eval-temporal: %s/rig.json: %s\n", dir.c_str(),
                 rig.ok() ? "not two cameras" : rig.status().to_string().c_str());
    std::exit(1);
  }
  std::vector<Image> left, right;
  for (int f = 0; f < frames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", f);
    Result<Image> a = read_image(dir + "/left/" + name), b = read_image(dir + "/right/" + name);
    if (!a.ok() || !b.ok()) {
      std::fprintf(stderr, "eval-temporal: EuRoC frame %d unreadable\n", f);
      std::exit(1);
    }
    left.push_back(std::move(a).value());
    right.push_back(std::move(b).value());
  }
  const auto input = [&](int f) {
    return std::pair{ViewInput{(*rig)[0], left[f], {}},
                     std::optional<ViewInput>(ViewInput{(*rig)[1], right[f], {}})};
  };
  const double k = disparity_scale((*rig)[0].view, norm((*rig)[1].view.C() - (*rig)[0].view.C()));
  std::printf("\nEuRoC V1_01, %d frames (moving camera; left view)\n", frames);
  std::printf(
      "| encoder | temporal noise over unchanged pixels, mean |dD| px | unchanged pixels %% | δ "
      "kept %% |\n|---|---|---|---|\n");
  for (const bool temporal : {false, true}) {
    const Run run = encode_all(frames, temporal, input);
    double noise = 0, kept = 0;
    long n = 0, total = 0;
    for (int f = 1; f < frames; ++f) {
      const Image& a = run.frames[f - 1][0].texture;
      const Image& b = run.frames[f][0].texture;
      kept += run.kept[f];
      const int w = a.width(), h = a.height();
      for (int y = 2; y + 2 < h; ++y)
        for (int x = 2; x + 2 < w; ++x) {
          ++total;
          double diff = 0;
          for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx)
              diff += std::abs(int(a.at(x + dx, y + dy, 1)) - int(b.at(x + dx, y + dy, 1)));
          if (diff / 25 > 1.0) continue;
          noise += std::abs(double(run.frames[f][0].delta.at(x, y)) -
                            run.frames[f - 1][0].delta.at(x, y)) *
                   k;
          ++n;
        }
    }
    std::printf("| %s | %.4f | %.1f | %.1f |\n",
                temporal ? "SequenceEncoder" : "encode_frame (from scratch)",
                noise / double(std::max(n, 1L)), 100.0 * double(n) / double(std::max(total, 1L)),
                100.0 * kept / std::max(frames - 1, 1));
  }
}

}  // namespace

int main(int argc, char** argv) {
  int width = 480, height = 270, frames = 6, euroc_frames = 4;
  std::string euroc_dir;
  bool require = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--size" && has && parse_size(argv[i + 1], width, height) == 0) {
      ++i;
    } else if (a == "--frames" && has && (frames = std::atoi(argv[i + 1])) >= 2) {
      ++i;
    } else if (a == "--require") {
      require = true;
    } else if (a == "--euroc" && has) {
      euroc_dir = argv[++i];
    } else if (a == "--euroc-frames" && has && (euroc_frames = std::atoi(argv[i + 1])) >= 2) {
      ++i;
    } else {
      std::fprintf(stderr,
                   "usage: stereocast-eval-temporal [--size WxH] [--frames N>=2] [--euroc DIR] "
                   "[--euroc-frames N>=2] [--require]\n");
      return 1;
    }
  }
  const auto f = synthetic(width, height, frames);
  if (!euroc_dir.empty()) euroc(euroc_dir, euroc_frames);
  if (require && !(f[1].first <= 0.25 * f[0].first && f[1].second <= f[0].second + 0.5)) {
    std::fprintf(stderr,
                 "eval-temporal: the temporal noise is not a quarter of the "
                 "from-scratch figure, or bad-1 got worse\n");
    return 1;
  }
  return 0;
}
