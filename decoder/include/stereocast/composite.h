// Combining warped references into one hole-free eye image (McMillan & Bishop §3, §4).
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "stereocast/exposure.h"
#include "stereocast/warp.h"

namespace stereocast {

// Adds `next` (another reference warped to the same desired view, with blending weight
// `next_weight` > 0) to `accumulated`, whose per-pixel blending weights are `weight`:
//  - where `accumulated` has a hole, `next` fills it;
//  - where both cover a pixel and one δ' is larger by more than `same_surface_tolerance`
//    (relative), the nearer wins;
//  - otherwise both see the same surface and are blended by weight.
// accumulated.holes keeps marking only the pixels that no reference covered.
void composite(WarpedImage& accumulated, Plane<float>& weight, const WarpedImage& next,
               float next_weight, double same_surface_tolerance = 0.02);

// The same onto an `accumulated` whose covered pixels all weigh `accumulated_weight` (one
// reference warped so far), without a weight plane: what a view from two references needs,
// in 8 MiB less at 1080p. The result is that of the plane filled with accumulated_weight.
void composite(WarpedImage& accumulated, float accumulated_weight, const WarpedImage& next,
               float next_weight, double same_surface_tolerance = 0.02);

// How fill_holes_from_background() colours a hole. Both take, of the nearest covered pixels
// to a hole's left, right, above and below, those within 10% of the farthest (smallest δ')
// and blend what they give by inverse distance; they differ in what a candidate gives.
enum class HoleFill {
  // Its own colour: smooth, but a wide disocclusion becomes streaks along rows and columns.
  kNearestBackground,
  // The hole mirrored about its edge: the hole pixel k samples from the candidate takes the
  // background sample k - 1 beyond it, so the background's texture continues (as its mirror
  // image) into the hole; where that sample is not covered background, the candidate's own
  // colour. O(1) more per hole pixel.
  kBackgroundReflection,
  // The background's periodic extension: where the covered background beyond the candidate
  // (on its surface, along the line from the hole) repeats with a period P of 2..24
  // samples (normalised autocorrelation >= 0.6 over up to 48 samples), the hole pixel k
  // samples from it takes the sample P * ceil(k / P) - k beyond it, so a periodic texture
  // continues in phase, whatever its orientation; elsewhere the candidate's own colour.
  // Each candidate's period is estimated once per run of holes it serves.
  kPeriodicExtension,
};

// Fills every hole from the background side by `rule` (HoleFill), and gives it the farthest
// δ'. Disocclusions reveal background, so foreground is never smeared into them; covered
// pixels are left as they are, and are all the fill reads, so filling again with another rule
// replaces the first fill. `holes` is left as it was: it still says which pixels were
// synthesised rather than warped. synthesize_view() uses the default rule.
void fill_holes_from_background(WarpedImage& image, HoleFill rule = HoleFill::kNearestBackground);

// How a synthesised pixel gets its colour.
enum class ColourFetch {
  // The forward warps' own colours, composited (facets interpolate linearly between samples).
  kForwardWarp,
  // The forward warps give only the surface (δ') of each desired pixel; its colour is read
  // back from every reference that sees that surface, at the surface's exact position there,
  // with a bicubic interpolator, and blended.
  kBackwardBicubic,
  // The same with bilinear interpolation: a quarter of the taps, eight pixels at a time where
  // the CPU has AVX2; on the held-out real cameras within 0.06 dB of bicubic.
  kBackwardBilinear,
};

// "bicubic", "bilinear" or "forward" (the tools' and bindings' names); anything else: nothing.
std::optional<ColourFetch> parse_colour_fetch(std::string_view name);

// The search of a desired view's δ' for the value at which the two nearest references agree
// in colour (see decoder/src/delta_refinement.h for the reasoning).
struct DeltaRefinementOptions {
  // Hypotheses cover ±range_px of relative parallax between the two references, in steps of
  // step_px; a range of 0 (the default) turns the refinement off. With 2 px it measured
  // +0.44 dB on Cones im4 from ground-truth disparity, nothing on the encoder's own streams
  // (whose errors are larger than a search of a few pixels), at about 2.5 times the cost of
  // a view (1248x482, two references: 0.32 s -> 0.79 s on one core).
  double range_px = 0.0;
  double step_px = 0.5;
  // Colour disagreement is averaged over a (2·window + 1)² square of desired pixels.
  int window = 2;
  // Added per step away from the transmitted δ', in the units of that average (squared
  // grey-level difference per channel): the transmitted δ' wins near-ties.
  double penalty_per_step = 2.0;
};

struct SynthesisOptions {
  WarpOptions warp;
  ColourFetch fetch = ColourFetch::kBackwardBicubic;
  // Whether the references after the nearest blend with it where they see the same surface
  // (and override it where they see a nearer one), or only fill what it could not see
  // (warp_into_holes): the paper's order, at a small part of the cost of the second
  // reference's warp, but with no averaging of noise or exposure across the references.
  bool blend_references = true;
  // How the references after the nearest are reconstructed when they only fill
  // (blend_references = false); empty: as the nearest (warp.reconstruction). What they fill
  // is disocclusions, next to the background, which the residual hole filling completes from
  // the background side: point samples, the cheapest, measured within 0.35 dB of splats on
  // the synthetic scenes (test_composite), at about half the cost of a splat warp.
  std::optional<Reconstruction> filling_reconstruction;
  // A reference sees a desired pixel's surface when its own δ at the back-projected
  // position, warped to the desired view, lands within this many pixels of the pixel.
  double visibility_px = 2.0;
  // Where a farther reference puts a nearer surface over what the nearest reference shows,
  // but the nearest reference sees through that surface (its own δ there is farther), the
  // farther reference's surface is dropped as its disparity error.
  bool trust_nearest = true;
  // The backward fetch weighs each reference by 1 / distance^distance_exponent (distance of
  // its centre to the desired centre): 1 interpolates linearly between two references. (An
  // error in δ displaces a sample in proportion to that distance, which argues for more; on
  // the real held-out cameras 1 measured best, as averaging the two also averages noise.)
  double distance_exponent = 1.0;
  // When on, applied before the backward fetch, with the two references nearest the view.
  DeltaRefinementOptions refinement;
  // Where the desired view magnifies every reference (each reference pixel covering k x k
  // desired pixels or more, k >= 2), the forward part is synthesised on a view k times
  // coarser and brought up (decoder/src/view_density.h); the colours are still read back per
  // desired pixel. k is at most this; 1 synthesises every view at its own size.
  int max_density_factor = 8;
  // The exposure correction each reference's texture carries (UnitReferences::exposure), in
  // the order of the references; empty: none. The output is returned to the exposure
  // interpolated at the desired view (exposure_at_view, by the blending weights).
  std::vector<ExposureCorrection> exposure;
};

// The real-time configuration (README, Benchmarks): Jacobian splats, forward colours, the
// references after the nearest only filling what it could not see, with point samples.
SynthesisOptions real_time_synthesis();

// Storage a synthesis reuses from call to call (no per-frame allocation once sized).
struct SynthesisScratch {
  WarpedImage warped;
  WarpedImage coarse;  // the forward part at the references' density (max_density_factor)
  Plane<float> weight;
  // The δ' refinement's per-pixel step and cost, its window sums, and the windowed cost of
  // each hypothesis.
  Plane<float> refinement_step, refinement_cost, refinement_column_sum, refinement_column_count;
  std::vector<Plane<float>> refinement_window_costs;
};

// A whole view from several references: the one whose centre is nearest the desired centre
// is warped first, the others add what it could not see and blend where they see the same
// surface, each weighted by 1 / (distance of its centre to the desired centre); then the
// references' occlusion layers (Reference::occlusion_layer), nearest first, fill what no main
// plane covered, and the residual holes are filled from the background side. With a backward
// ColourFetch the δ' of the pixels the two nearest references both see is refined by their colour
// agreement, and the colour of every covered pixel is read back from the references that see
// its surface (SynthesisOptions). A view that magnifies every reference has its forward part
// done at the references' density and brought up (max_density_factor). `out.holes` marks what
// no reference's forward warp (main plane or layer) covered; `out.delta` is the δ' the colours
// were fetched with. The exposure, when given, is returned to the one interpolated at the
// desired view.
void synthesize_view(std::span<const Reference* const> references, const View& desired,
                     const SynthesisOptions& options, WarpedImage& out, SynthesisScratch& scratch);
// The same with default synthesis options around `options`.
void synthesize_view(std::span<const Reference* const> references, const View& desired,
                     const WarpOptions& options, WarpedImage& out, SynthesisScratch& scratch);

}  // namespace stereocast
