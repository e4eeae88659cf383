// Combining warped references into one hole-free eye image (McMillan & Bishop §3, §4).
#pragma once

#include <span>

#include "stereocast/warp.h"

namespace stereocast {

// Adds what `secondary` saw to `primary` (both warped to the same desired view): primary's
// holes take secondary's samples, and where both cover a pixel the one whose δ' is larger by
// more than `same_surface_tolerance` (relative) wins, since it is nearer. primary.holes
// keeps marking only the pixels that neither reference covered.
void composite_nearer(WarpedImage& primary, const WarpedImage& secondary,
                      double same_surface_tolerance = 0.02);

// Fills every hole from the background side: of the nearest covered pixels to its left and
// right on the same row, the one with the smaller δ' (farther) gives its colour and δ'.
// Disocclusions reveal background, so foreground is never smeared into them. `holes` is left
// as it was: it still says which pixels were synthesised rather than warped.
void fill_holes_from_background(WarpedImage& image);

// A whole view from several references: the one whose centre is nearest the desired centre
// is warped first, the others fill what it could not see (composite_nearer), then the
// residual holes are filled from the background side. `out.holes` marks what no reference
// covered. `scratch` holds each further warp (reused across calls to avoid allocation).
void synthesize_view(std::span<const Reference* const> references, const View& desired,
                     const WarpOptions& options, WarpedImage& out, WarpedImage& scratch);

}  // namespace stereocast
