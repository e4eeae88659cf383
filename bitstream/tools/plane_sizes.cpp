// stereocast-plane-sizes IMAGE DISPARITY [FOCAL BASELINE SCALE]: the coded sizes of one
// view's planes under every plane coding, for measuring the format on real data (e.g. the
// Middlebury Cones pair: disparity = grey / SCALE px, 0 unknown; δ = D / (f·b)).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "stereocast/bitstream.h"
#include "stereocast/image_io.h"
#include "stereocast/plane_digest.h"

namespace {

using namespace stereocast;

struct Sizes {
  std::uint64_t texture = 0, delta = 0;
};

Sizes coded_sizes(const AccessUnit& unit, const StreamOptions& o) {
  StreamWriter w(o);
  if (Status s = w.add(unit); !s.ok()) {
    std::fprintf(stderr, "plane-sizes: %s\n", s.to_string().c_str());
    std::exit(2);
  }
  Result<DecodedStream> d = read_stream(w.finish());
  if (!d.ok()) std::exit(3);
  return {d->unit_info[0].views[0].texture_bytes, d->unit_info[0].views[0].delta_bytes};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: stereocast-plane-sizes IMAGE DISPARITY [FOCAL BASELINE SCALE]\n");
    return 2;
  }
  const double f = argc > 3 ? std::stod(argv[3]) : 450, b = argc > 4 ? std::stod(argv[4]) : 1;
  const double scale = argc > 5 ? std::stod(argv[5]) : 4;
  Result<Image> image = read_image(argv[1]);
  Result<Plane<float>> disparity = read_scalar_map(argv[2]);
  if (!image.ok() || !disparity.ok()) {
    std::fprintf(stderr, "plane-sizes: cannot read %s or %s\n", argv[1], argv[2]);
    return 2;
  }
  const int w = image->width(), h = image->height();
  AccessUnit unit;
  unit.views.push_back({"view", *View::pinhole(w, h, f, Vec3{}), *image, DeltaMap(w, h), {}});
  std::uint64_t known = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float g = disparity->at(x, y);
      unit.views[0].delta.at(x, y) = g > 0 ? float(g / scale / (f * b)) : kUnknownDelta;
      known += g > 0;
    }
  std::printf("%s: %dx%d, %.1f%% of δ known; PNG file %llu bytes\n", argv[1], w, h,
              100.0 * double(known) / (double(w) * h),
              static_cast<unsigned long long>(std::filesystem::file_size(argv[1])));
  const double step = delta_step_for_disparity(unit.views[0].view, b, 1.0 / 20);
  std::printf("δ step for 1/20 px disparity error: %.6g (disparity step %.4f px)\n", step,
              step * f * b);
  for (int level : {9, 19})
    for (Predictor p : {Predictor::kNone, Predictor::kLeft, Predictor::kMed})
      for (bool green : {false, true}) {
        StreamOptions o;
        o.zstd_level = level;
        o.texture_predictor = o.delta_predictor = p;
        o.texture_subtract_green = green;
        o.delta_step = step;
        const Sizes s = coded_sizes(unit, o);
        std::printf("zstd %2d predictor %-4s %-10s texture %7llu  δ %6llu  (δ/texture %.1f%%)\n",
                    level, predictor_name(p).c_str(), green ? "G,R-G,B-G" : "R,G,B",
                    static_cast<unsigned long long>(s.texture),
                    static_cast<unsigned long long>(s.delta),
                    100.0 * double(s.delta) / double(s.texture));
      }
  for (double fine : {0.0, step / 4}) {
    StreamOptions o;
    o.delta_step = fine;
    const Sizes s = coded_sizes(unit, o);
    std::printf("δ step %.4g (finest=0 means the range over 65535 codes): δ %llu bytes\n", fine,
                static_cast<unsigned long long>(s.delta));
  }
  for (int q : {75, 90, 95}) {
    StreamOptions o;
    o.texture = TextureCoding::kJpeg;
    o.jpeg_quality = q;
    std::printf("JPEG quality %d (4:2:0): texture %llu bytes\n", q,
                static_cast<unsigned long long>(coded_sizes(unit, o).texture));
  }
  return 0;
}
