// The temporal test of sequence_encoder.h. Noise: the images' noise σ is the smaller of two
// estimates that each overstate it in their own failure case — Immerkær's spatial estimate
// (from the Laplacian-like difference of two second derivatives; textured images read noisier
// than they are) and the temporal one, 1.4826·median|ΔY|/√2 (a scene mostly in motion reads
// noisier). A neighbourhood is unchanged when the mean absolute luma difference over its 5x5
// samples is below 2σ (the mean of |n₁ − n₂| is 1.13σ, and the 25-sample mean varies by
// about 0.17σ), with a floor of half a code for the 8-bit rounding of noise-free images.
#include "stereocast/sequence_encoder.h"

#include <algorithm>
#include <cmath>

namespace stereocast {
namespace {

constexpr int kRadius = 2;  // 5x5 neighbourhoods

Plane<float> luma(const Image& t) {
  Plane<float> y(t.width(), t.height());
  for (int r = 0; r < t.height(); ++r) {
    const std::uint8_t* px = t.row(r);
    for (int x = 0; x < t.width(); ++x, px += 3)
      y.at(x, r) = 0.299f * px[0] + 0.587f * px[1] + 0.114f * px[2];
  }
  return y;
}

// Immerkær (1996), "Fast noise variance estimation": σ = √(π/2) / (6 (W−2)(H−2)) Σ |I * N|.
double spatial_noise(const Plane<float>& y) {
  const int w = y.width(), h = y.height();
  if (w < 3 || h < 3) return 0;
  double sum = 0;
  for (int r = 1; r + 1 < h; ++r)
    for (int x = 1; x + 1 < w; ++x) {
      const double v = y.at(x - 1, r - 1) - 2 * y.at(x, r - 1) + y.at(x + 1, r - 1) -
                       2 * y.at(x - 1, r) + 4 * y.at(x, r) - 2 * y.at(x + 1, r) +
                       y.at(x - 1, r + 1) - 2 * y.at(x, r + 1) + y.at(x + 1, r + 1);
      sum += std::abs(v);
    }
  return std::sqrt(M_PI / 2) * sum / (6.0 * (w - 2) * (h - 2));
}

double temporal_noise(const Plane<float>& a, const Plane<float>& b) {
  std::vector<float> d(a.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = std::abs(a.data()[i] - b.data()[i]);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return 1.4826 * d[d.size() / 2] / std::sqrt(2.0);
}

// Mean |a − b| over each 5x5 neighbourhood (clipped at the borders), from integral images.
Plane<float> local_difference(const Plane<float>& a, const Plane<float>& b) {
  const int w = a.width(), h = a.height();
  std::vector<double> sum(static_cast<std::size_t>(w + 1) * (h + 1), 0.0);
  const auto at = [&](int x, int y) -> double& {
    return sum[static_cast<std::size_t>(y) * (w + 1) + x];
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      at(x + 1, y + 1) = std::abs(a.at(x, y) - b.at(x, y)) + at(x, y + 1) + at(x + 1, y) - at(x, y);
  Plane<float> out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int x0 = std::max(x - kRadius, 0), x1 = std::min(x + kRadius + 1, w);
      const int y0 = std::max(y - kRadius, 0), y1 = std::min(y + kRadius + 1, h);
      const double s = at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0);
      out.at(x, y) = static_cast<float>(s / ((x1 - x0) * (y1 - y0)));
    }
  return out;
}

bool same_camera(const View& a, const View& b) {
  return a.width() == b.width() && a.height() == b.height() && a.C() == b.C() && a.P() == b.P();
}

}  // namespace

double keep_unchanged_delta(const std::vector<ReferenceView>& previous,
                            std::vector<ReferenceView>& current) {
  if (previous.size() != current.size() || current.empty()) return 0;
  const std::size_t n = current.size();
  std::vector<Plane<float>> changed(n);  // per view: the neighbourhood's change, in units of τ
  for (std::size_t v = 0; v < n; ++v) {
    if (!same_camera(previous[v].view, current[v].view)) return 0;
    const Plane<float> now = luma(current[v].texture), before = luma(previous[v].texture);
    const double sigma = std::min(spatial_noise(now), temporal_noise(now, before));
    const double tau = std::max(0.5, 2.0 * sigma);
    changed[v] = local_difference(now, before);
    for (std::size_t i = 0; i < changed[v].size(); ++i)
      changed[v].data()[i] = static_cast<float>(changed[v].data()[i] / tau);
  }
  std::size_t kept = 0, total = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const View& view = current[v].view;
    DeltaMap& delta = current[v].delta;
    const DeltaMap& old = previous[v].delta;
    for (int y = 0; y < view.height(); ++y)
      for (int x = 0; x < view.width(); ++x) {
        ++total;
        const float d = old.at(x, y);
        if (!is_known_delta(d) || d <= 0 || changed[v].at(x, y) > 1) continue;
        // The point it matched must be unchanged in every other view that sees it.
        const Vec3 X = view.point_at(x, y, d);
        bool unchanged = true;
        for (std::size_t o = 0; o < n && unchanged; ++o) {
          if (o == v) continue;
          const View::Projection p = current[o].view.project(X);
          const int px = static_cast<int>(std::lround(p.x)),
                    py = static_cast<int>(std::lround(p.y));
          unchanged = p.in_front && changed[o].contains(px, py) && changed[o].at(px, py) <= 1;
        }
        if (!unchanged) continue;
        delta.at(x, y) = d;
        ++kept;
      }
  }
  return total ? double(kept) / double(total) : 0;
}

SequenceEncoder::SequenceEncoder(EncoderOptions options) : options_(options) {}

Result<std::vector<ReferenceView>> SequenceEncoder::encode(const ViewInput& left,
                                                           const std::optional<ViewInput>& right,
                                                           EncodeDiagnostics* diagnostics) {
  STEREOCAST_ASSIGN_OR_RETURN(std::vector<ReferenceView> views,
                              encode_frame(left, right, options_, diagnostics));
  // Given δ is exact: nothing to stabilise (and a lone view has no other view to check).
  const bool estimated = right && !left.known_delta && !right->known_delta;
  kept_fraction_ = estimated ? keep_unchanged_delta(previous_, views) : 0;
  previous_ = views;
  return views;
}

}  // namespace stereocast
