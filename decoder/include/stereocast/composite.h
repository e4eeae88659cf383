// Combining warped references into one hole-free eye image (McMillan & Bishop §3, §4).
#pragma once

#include <span>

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

// Fills every hole from the background side: of the nearest covered pixels to its left,
// right, above and below, those within 10% of the farthest (smallest δ') are blended by
// inverse distance, and the hole takes the farthest δ'. Disocclusions reveal background, so
// foreground is never smeared into them. `holes` is left as it was: it still says which
// pixels were synthesised rather than warped.
void fill_holes_from_background(WarpedImage& image);

// Storage a synthesis reuses from call to call (no per-frame allocation once sized).
struct SynthesisScratch {
  WarpedImage warped;
  Plane<float> weight;
};

// A whole view from several references: the one whose centre is nearest the desired centre
// is warped first, the others add what it could not see and blend where they see the same
// surface, each weighted by 1 / (distance of its centre to the desired centre); then the
// residual holes are filled from the background side. `out.holes` marks what no reference
// covered.
void synthesize_view(std::span<const Reference* const> references, const View& desired,
                     const WarpOptions& options, WarpedImage& out, SynthesisScratch& scratch);

}  // namespace stereocast
