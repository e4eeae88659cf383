// synthesize_view(): forward warps decide what surface each desired pixel shows (paper §3:
// nearest reference first, the others composited by δ'), then colour is read back from every
// reference that sees that surface.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "back_projection.h"
#include "delta_refinement.h"
#include "stereocast/composite.h"
#include "view_density.h"
#include "warp_kernels.h"

namespace stereocast {
namespace {

// Relative δ' difference within which two references see one surface (composite()'s default).
constexpr double kSameSurface = 0.02;

double centre_distance(const Reference& r, const View& desired) {
  return norm(r.view().C() - desired.C());
}

// 1 / distance^exponent, bounded where a reference sits at the eye.
double blend_weight(const Reference& r, const View& desired, double exponent = 1.0) {
  return std::pow(std::max(centre_distance(r, desired), 1e-9), -exponent);
}

// Drops from `next` (a farther reference's warp) the samples that would cover what
// `accumulated` (the nearest reference's warp, and what was composited onto it) shows with a
// nearer surface that the nearest reference
// itself sees through: its own δ where that surface would lie in it is smaller (farther).
// The nearer surface is then a disparity error of the farther reference (which an error
// displaces more), not an occluder the nearest reference missed.
void drop_contradicted(const WarpedImage& accumulated, const detail::BackProjection& nearest,
                       double tolerance_px, WarpedImage& next) {
  const float nearer = float(1 + kSameSurface);
  for (int y = 0; y < next.colour.height(); ++y) {
    std::uint8_t* const next_holes = next.holes.row(y);
    const float* const next_delta = next.delta.row(y);
    const float* const delta = accumulated.delta.row(y);
    for (int x = 0; x < next.colour.width(); ++x) {
      // A hole's δ' is NaN, which fails the test: only pixels both warps cover go on.
      const float d = next_delta[x];
      if (!(d > nearer * delta[x])) continue;
      double u, v;
      if (!nearest.locate(x, y, d, u, v) || nearest.sees(x, y, u, v, tolerance_px)) continue;
      if (nearest.own_delta(u, v) < nearest.reference_delta(x, y, d)) next_holes[x] = 1;
    }
  }
}

// The occlusion layers (spec/bitstream.md §8.2), nearest reference's first, into what the
// main planes left uncovered: a layer lies behind its view's surface, so wherever a main
// plane covers a pixel it wins, and a hole is a disocclusion the layer was made to fill.
void warp_occlusion_layers(const std::vector<const Reference*>& by_distance, const View& desired,
                           const WarpOptions& options, WarpedImage& out) {
  for (const Reference* r : by_distance)
    if (const Reference* layer = r->occlusion_layer())
      warp_into_holes(*layer, desired, options, out);
}

// The forward part: the nearest reference warped, the others composited by δ', the occlusion
// layers warped into what is left, residual holes filled from the background side (their δ'
// too).
void composite_forward(const std::vector<const Reference*>& by_distance, const View& desired,
                       const SynthesisOptions& synthesis, WarpedImage& out,
                       SynthesisScratch& scratch) {
  const WarpOptions& options = synthesis.warp;
  warp_into(*by_distance.front(), desired, options, out);
  if (!synthesis.blend_references) {
    WarpOptions filling = options;
    filling.reconstruction = synthesis.filling_reconstruction.value_or(options.reconstruction);
    for (std::size_t i = 1; i < by_distance.size(); ++i)
      warp_into_holes(*by_distance[i], desired, filling, out);
    warp_occlusion_layers(by_distance, desired, filling, out);
    fill_holes_from_background(out);
    return;
  }
  const detail::BackProjection nearest(*by_distance.front(), desired);
  const float nearest_weight = float(blend_weight(*by_distance.front(), desired));
  // Two references need no weight plane: every pixel the first covers weighs the same.
  const bool uniform = by_distance.size() <= 2;
  if (!uniform) {
    if (!scratch.weight.same_size(out.colour))
      scratch.weight = Plane<float>(desired.width(), desired.height());
    scratch.weight.fill(nearest_weight);
  }
  for (std::size_t i = 1; i < by_distance.size(); ++i) {
    warp_into(*by_distance[i], desired, options, scratch.warped);
    if (synthesis.trust_nearest)
      drop_contradicted(out, nearest, synthesis.visibility_px, scratch.warped);
    const float weight = float(blend_weight(*by_distance[i], desired));
    if (uniform)
      composite(out, nearest_weight, scratch.warped, weight, kSameSurface);
    else
      composite(out, scratch.weight, scratch.warped, weight, kSameSurface);
  }
  warp_occlusion_layers(by_distance, desired, options, out);
  fill_holes_from_background(out);
}

// Returns `out`'s colours from the common exposure to the one interpolated at `desired`.
void restore_view_exposure(std::span<const Reference* const> references, const View& desired,
                           const std::vector<ExposureCorrection>& applied, WarpedImage& out) {
  if (applied.size() != references.size()) return;
  std::vector<double> weights;
  for (const Reference* r : references) weights.push_back(blend_weight(*r, desired));
  const ExposureCorrection at_view = exposure_at_view(applied, weights);
  correct_colours(at_view, out.colour);
}

}  // namespace

std::optional<ColourFetch> parse_colour_fetch(std::string_view name) {
  if (name == "bicubic") return ColourFetch::kBackwardBicubic;
  if (name == "bilinear") return ColourFetch::kBackwardBilinear;
  if (name == "forward") return ColourFetch::kForwardWarp;
  return std::nullopt;
}

SynthesisOptions real_time_synthesis() {
  SynthesisOptions options;
  options.warp.reconstruction = Reconstruction::kSplats;
  options.fetch = ColourFetch::kForwardWarp;
  options.blend_references = false;
  options.filling_reconstruction = Reconstruction::kPoints;
  return options;
}

void synthesize_view(std::span<const Reference* const> references, const View& desired,
                     const SynthesisOptions& options, WarpedImage& out, SynthesisScratch& scratch) {
  if (references.empty()) {
    out.reset(desired.width(), desired.height());
    return;
  }
  std::vector<const Reference*> by_distance(references.begin(), references.end());
  std::stable_sort(by_distance.begin(), by_distance.end(),
                   [&](const Reference* a, const Reference* b) {
                     return centre_distance(*a, desired) < centre_distance(*b, desired);
                   });
  // The surfaces carry no detail finer than a reference pixel: where those cover several
  // desired pixels, the forward part runs at the references' density.
  if (const int k = detail::density_factor(references, desired, options.max_density_factor);
      k >= 2) {
    composite_forward(by_distance, detail::coarser_view(desired, k), options, scratch.coarse,
                      scratch);
    detail::upsample_forward(scratch.coarse, k, kSameSurface, desired.width(), desired.height(),
                             out);
  } else {
    composite_forward(by_distance, desired, options, out, scratch);
  }
  const bool backward = options.fetch != ColourFetch::kForwardWarp;
  if (backward && by_distance.size() >= 2)
    detail::refine_delta_by_photo_consistency(*by_distance[0], *by_distance[1], desired,
                                              options.refinement, out.delta, scratch);
  if (backward) {
    std::vector<detail::FetchSource> sources;
    for (const Reference* r : by_distance)
      sources.push_back({r, blend_weight(*r, desired, options.distance_exponent)});
    const detail::FetchFilter filter = options.fetch == ColourFetch::kBackwardBicubic
                                           ? detail::FetchFilter::kBicubic
                                           : detail::FetchFilter::kBilinear;
    detail::active_warp_kernels().fetch_backward(sources, desired, options.visibility_px, filter,
                                                 out);
  }
  if (!options.exposure.empty()) restore_view_exposure(references, desired, options.exposure, out);
}

void synthesize_view(std::span<const Reference* const> references, const View& desired,
                     const WarpOptions& options, WarpedImage& out, SynthesisScratch& scratch) {
  SynthesisOptions synthesis;
  synthesis.warp = options;
  synthesize_view(references, desired, synthesis, out, scratch);
}

}  // namespace stereocast
