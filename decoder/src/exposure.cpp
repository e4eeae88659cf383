#include "stereocast/exposure.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace stereocast {
namespace {

// Samples of `anchor` that `warped` (the other reference in the anchor's view) reproduces
// as the same surface, with a margin of one pixel where δ agrees all around.
std::vector<std::size_t> co_visible_samples(const Reference& anchor, const WarpedImage& warped) {
  const int W = anchor.view().width(), H = anchor.view().height();
  const auto agrees = [&](int x, int y) {
    const float a = anchor.delta().at(x, y), w = warped.delta.at(x, y);
    return !warped.holes.at(x, y) && is_known_delta(a) && std::abs(w - a) <= 0.01f * a;
  };
  std::vector<std::size_t> samples;
  for (int y = 1; y + 1 < H; ++y) {
    for (int x = 1; x + 1 < W; ++x) {
      bool all = true;
      for (int dy = -1; dy <= 1 && all; ++dy)
        for (int dx = -1; dx <= 1 && all; ++dx) all = agrees(x + dx, y + dy);
      if (all) samples.push_back(std::size_t(y) * W + x);
    }
  }
  return samples;
}

struct LineFit {
  double gain = 1, offset = 0, sigma = 0;
};

// Least squares a ≈ gain·b + offset over the samples with keep[i].
LineFit fit_line(const std::vector<double>& a, const std::vector<double>& b,
                 const std::vector<char>& keep) {
  double n = 0, sa = 0, sb = 0, sbb = 0, sab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!keep[i]) continue;
    n += 1, sa += a[i], sb += b[i], sbb += b[i] * b[i], sab += a[i] * b[i];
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
  for (std::size_t i = 0; i < a.size(); ++i)
    if (keep[i]) sse += std::pow(a[i] - (f.gain * b[i] + f.offset), 2);
  f.sigma = n > 0 ? std::sqrt(sse / n) : 0;
  return f;
}

// Every k-th sample of every k-th row of `r`, as the view whose pixel (x, y) is r's (kx, ky):
// the same C and O, U and V k times longer (spec/conventions.md's P = [U | V | O]).
Reference decimated(const Reference& r, int k) {
  const View& v = r.view();
  const int w = (v.width() + k - 1) / k, h = (v.height() + k - 1) / k;
  Image colour(w, h, 3);
  DeltaMap delta(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) colour.at(x, y, c) = r.colour().at(k * x, k * y, c);
      delta.at(x, y) = r.delta().at(k * x, k * y);
    }
  const View small =
      View::from_uvo(v.C(), v.U() * double(k), v.V() * double(k), v.O(), w, h).value();
  return Reference::create(small, std::move(colour), std::move(delta)).value();
}

}  // namespace

ExposureCorrection fit_exposure(const Reference& anchor_in, const Reference& other_in,
                                long min_samples) {
  // A global gain and offset per channel: tens of thousands of co-visible samples fix them
  // as well as millions (the standard error of a least-squares fit falls as 1/√n), so large
  // references are fitted on a regular subsample of both, at most about 2^16 samples (the
  // receiver does this for every unit: at 1080p on 2^18 samples it cost 43 ms a unit, more
  // than decoding it; now 6 ms).
  constexpr double kSampleBudget = 1 << 16;
  const double pixels = double(anchor_in.view().width()) * anchor_in.view().height();
  const int k = std::max(1, static_cast<int>(std::floor(std::sqrt(pixels / kSampleBudget))));
  const std::optional<Reference> small_anchor =
      k > 1 ? std::optional(decimated(anchor_in, k)) : std::nullopt;
  const std::optional<Reference> small_other =
      k > 1 ? std::optional(decimated(other_in, k)) : std::nullopt;
  const Reference& anchor = small_anchor ? *small_anchor : anchor_in;
  const Reference& other = small_other ? *small_other : other_in;
  min_samples = std::max(1L, min_samples / (long(k) * k));
  ExposureCorrection correction;
  const WarpedImage warped = warp(other, anchor.view());
  const std::vector<std::size_t> samples = co_visible_samples(anchor, warped);
  if (long(samples.size()) < min_samples) return correction;
  for (int c = 0; c < 3; ++c) {
    std::vector<double> a(samples.size()), b(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      a[i] = anchor.colour().data()[3 * samples[i] + c];
      b[i] = warped.colour.data()[3 * samples[i] + c];
    }
    std::vector<char> keep(samples.size(), 1);
    LineFit f = fit_line(a, b, keep);
    for (std::size_t i = 0; i < samples.size(); ++i)
      keep[i] = std::abs(a[i] - (f.gain * b[i] + f.offset)) <= 3 * f.sigma + 0.5;
    f = fit_line(a, b, keep);
    correction.gain[c] = f.gain;
    correction.offset[c] = f.offset;
  }
  correction.samples = long(samples.size());
  return correction;
}

namespace {

// One table per channel: the same rounding as per sample, 256 evaluations instead of 3·w·h.
struct ExposureTable {
  std::array<std::array<std::uint8_t, 256>, 3> table;
  explicit ExposureTable(const ExposureCorrection& correction) {
    for (int c = 0; c < 3; ++c)
      for (int u = 0; u < 256; ++u)
        table[c][u] = std::uint8_t(
            std::clamp(std::lround(correction.gain[c] * u + correction.offset[c]), 0L, 255L));
  }
  Image applied(Image texture) const {
    std::uint8_t* p = texture.data();
    for (std::size_t i = 0; i + 2 < texture.size(); i += 3) {
      p[i] = table[0][p[i]];
      p[i + 1] = table[1][p[i + 1]];
      p[i + 2] = table[2][p[i + 2]];
    }
    return texture;
  }
};

// The layer shows the same camera's exposure, so it gets the same correction.
void correct_layer(const Reference* layer, const ExposureTable& table, Reference& out) {
  if (layer) (void)out.set_occlusion_layer(table.applied(layer->colour()), layer->delta());
}

}  // namespace

Reference apply_exposure(const Reference& reference, const ExposureCorrection& correction) {
  const ExposureTable table(correction);
  Reference out =
      Reference::create(reference.view(), table.applied(reference.colour()), reference.delta())
          .value();
  correct_layer(reference.occlusion_layer(), table, out);
  return out;
}

Reference apply_exposure(Reference&& reference, const ExposureCorrection& correction) {
  const ExposureTable table(correction);
  const View view = reference.view();
  std::optional<Reference> layer;
  if (reference.occlusion_layer()) layer = *reference.occlusion_layer();
  Reference::Planes planes = std::move(reference).release();
  Reference out =
      Reference::create(view, table.applied(std::move(planes.colour)), std::move(planes.delta))
          .value();
  correct_layer(layer ? &*layer : nullptr, table, out);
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
