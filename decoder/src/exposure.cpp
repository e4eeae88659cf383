#include "stereocast/exposure.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include "back_projection.h"
#include "resample.h"
#include "row_kernels.h"

namespace stereocast {
namespace {

// One co-visible sample: the anchor's colour at one of its pixels and the other reference's
// at the same surface point.
struct ColourPair {
  std::array<float, 3> anchor, other;
};

// The anchor's pixels on a grid of step `step` whose surface the other reference sees too,
// away from edges in both: the anchor's δ agrees with the grid pixel's to 1% over its 3x3
// neighbourhood, and the pixel's surface point, found in `other` by that δ
// (BackProjection::locate), has `other`'s own δ within 1% of that point's δ there at all four
// samples around it. An occluder in front of the point, or another surface, fails the second
// test; the other's colour is read there bilinearly. Nothing is warped: each candidate costs
// one projection and thirteen δ reads.
//
// Into `samples`, whose storage a caller keeps from one unit to the next (fresh pages cost
// more than the fit on the machines measured).
void co_visible_samples(const Reference& anchor, const Reference& other, int step,
                        std::vector<ColourPair>& samples) {
  const int W = anchor.view().width(), H = anchor.view().height();
  const int OW = other.view().width(), OH = other.view().height();
  const detail::BackProjection to_other(other, anchor.view());
  const auto close = [](float d, double ref) { return std::abs(d - ref) <= 0.01 * ref; };
  samples.clear();
  for (int y = 1; y + 1 < H; y += step) {
    for (int x = 1; x + 1 < W; x += step) {
      const float a = anchor.delta().at(x, y);
      if (!is_known_delta(a)) continue;
      bool smooth = true;
      for (int dy = -1; dy <= 1 && smooth; ++dy)
        for (int dx = -1; dx <= 1 && smooth; ++dx)
          smooth = is_known_delta(anchor.delta().at(x + dx, y + dy)) &&
                   close(anchor.delta().at(x + dx, y + dy), a);
      double u, v;
      if (!smooth || !to_other.locate(x, y, a, u, v)) continue;
      const int u0 = int(std::floor(u)), v0 = int(std::floor(v));
      if (u0 < 0 || v0 < 0 || u0 + 1 >= OW || v0 + 1 >= OH) continue;
      const double expected = to_other.reference_delta(x, y, a);
      bool seen = expected > 0;
      for (int k = 0; k < 4 && seen; ++k) {
        const float d = other.delta().at(u0 + (k & 1), v0 + (k >> 1));
        seen = is_known_delta(d) && close(d, expected);
      }
      if (!seen) continue;
      ColourPair pair;
      for (int c = 0; c < 3; ++c) pair.anchor[c] = anchor.colour().at(x, y, c);
      pair.other = detail::sample_bilinear(other.colour(), u, v);
      samples.push_back(pair);
    }
  }
}

struct LineFit {
  double gain = 1, offset = 0, sigma = 0;
};

// Least squares anchor ≈ gain·other + offset in channel c over the samples, or with `trim`
// over those within 3 sigma (+ half a level) of that earlier fit only.
LineFit fit_line(std::span<const ColourPair> samples, int c, const LineFit* trim = nullptr) {
  const auto kept = [&](const ColourPair& p) {
    return !trim || std::abs(p.anchor[c] - (trim->gain * p.other[c] + trim->offset)) <=
                        3 * trim->sigma + 0.5;
  };
  double n = 0, sa = 0, sb = 0, sbb = 0, sab = 0;
  for (const ColourPair& p : samples) {
    if (!kept(p)) continue;
    const double a = p.anchor[c], b = p.other[c];
    n += 1, sa += a, sb += b, sbb += b * b, sab += a * b;
  }
  LineFit f;
  const double var_b = n * sbb - sb * sb;
  if (n < 2 || var_b <= 1e-9 * n * n) {  // flat colour: an offset only
    f.offset = n > 0 ? (sa - sb) / n : 0;
  } else {
    f.gain = (n * sab - sa * sb) / var_b;
    f.offset = (sa - f.gain * sb) / n;
  }
  double sse = 0;
  for (const ColourPair& p : samples) {
    if (!kept(p)) continue;
    const double r = p.anchor[c] - (f.gain * p.other[c] + f.offset);
    sse += r * r;
  }
  f.sigma = n > 0 ? std::sqrt(sse / n) : 0;
  return f;
}

}  // namespace

ExposureCorrection fit_exposure(const Reference& anchor, const Reference& other, long min_samples) {
  // A global gain and offset per channel: tens of thousands of co-visible samples fix them
  // as well as millions (the standard error of a least-squares fit falls as 1/√n), so large
  // references are fitted on a regular grid of the anchor's pixels, at most about 2^16 of
  // them (the receiver does this for every unit: at 1080p it cost 43 ms a unit on 2^18
  // samples, more than decoding the unit, and 6 ms on a warp of both references decimated).
  constexpr double kSampleBudget = 1 << 16;
  const double pixels = double(anchor.view().width()) * anchor.view().height();
  const int k = std::max(1, static_cast<int>(std::floor(std::sqrt(pixels / kSampleBudget))));
  min_samples = std::max(1L, min_samples / (long(k) * k));
  ExposureCorrection correction;
  thread_local std::vector<ColourPair> samples;
  co_visible_samples(anchor, other, k, samples);
  if (long(samples.size()) < min_samples) return correction;
  for (int c = 0; c < 3; ++c) {
    const LineFit first = fit_line(samples, c);
    const LineFit f = fit_line(samples, c, &first);
    correction.gain[c] = f.gain;
    correction.offset[c] = f.offset;
  }
  correction.samples = long(samples.size());
  return correction;
}

namespace {

// The layer shows the same camera's exposure, so it gets the same correction.
void correct_layer(const Reference* layer, const ExposureCorrection& correction, Reference& out) {
  if (!layer) return;
  Image colour = layer->colour();
  correct_colours(correction, colour);
  (void)out.set_occlusion_layer(std::move(colour), layer->delta());
}

}  // namespace

// One table per channel: the same rounding as per sample, 256 evaluations instead of 3·w·h.
void correct_colours(const ExposureCorrection& correction, Image& image) {
  detail::ChannelTables table;
  for (int c = 0; c < 3; ++c)
    for (int u = 0; u < 256; ++u)
      table[c][u] = std::uint8_t(std::clamp(std::lround(corrected(correction, c, u)), 0L, 255L));
  detail::map_colours(table, image);
}

Reference apply_exposure(const Reference& reference, const ExposureCorrection& correction) {
  Image colour = reference.colour();
  correct_colours(correction, colour);
  Reference out = Reference::create(reference.view(), std::move(colour), reference.delta()).value();
  correct_layer(reference.occlusion_layer(), correction, out);
  return out;
}

Reference apply_exposure(Reference&& reference, const ExposureCorrection& correction) {
  const View view = reference.view();
  std::optional<Reference> layer;
  if (reference.occlusion_layer()) layer = *reference.occlusion_layer();
  Reference::Planes planes = std::move(reference).release();
  correct_colours(correction, planes.colour);
  Reference out =
      Reference::create(view, std::move(planes.colour), std::move(planes.delta)).value();
  correct_layer(layer ? &*layer : nullptr, correction, out);
  return out;
}

ExposureCorrection exposure_at_view(std::span<const ExposureCorrection> applied,
                                    std::span<const double> weights) {
  ExposureCorrection view;  // identity
  double total = 0;
  for (std::size_t i = 0; i < applied.size() && i < weights.size(); ++i) total += weights[i];
  if (!(total > 0)) return view;
  for (int c = 0; c < 3; ++c) {
    // applied[i]⁻¹(u) = (u − offset) / gain, a line; their weighted mean is a line too.
    double gain = 0, offset = 0;
    for (std::size_t i = 0; i < applied.size() && i < weights.size(); ++i) {
      const double g = applied[i].gain[c] != 0 ? applied[i].gain[c] : 1.0;
      gain += weights[i] / g;
      offset -= weights[i] * applied[i].offset[c] / g;
    }
    view.gain[c] = gain / total;
    view.offset[c] = offset / total;
  }
  return view;
}

}  // namespace stereocast
