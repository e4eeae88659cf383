// Exemplar-based inpainting (Criminisi, Pérez & Toyama, "Region filling and object removal
// by exemplar-based image inpainting", IEEE TIP 2004) for the occlusion layer: what no
// reference saw behind a foreground edge is filled with patches of the background beside
// it, so that its texture continues instead of being smeared.
//
// Unlike the paper's single source region, what counts as known depends on the target: a
// pixel is usable for target t only if the δ of its known content is at most limit(t), so
// that the foreground that hides t is never copied into the layer behind it.
#pragma once

#include "stereocast/image.h"

namespace stereocast::encoder_internal {

struct ExemplarOptions {
  int patch_radius = 3;    // patches of (2r + 1)² pixels, r >= 1
  int search_radius = 24;  // source centres within this many pixels of the target, in x and y
};

// What inpainting reads and completes; all planes have one size.
struct ExemplarCanvas {
  Image colour;           // RGB: read where known, written at the targets
  DeltaMap known;         // δ of the content known at each pixel; +inf where nothing is
  Mask target;            // 1 = fill this pixel (its `known` must be +inf)
  DeltaMap target_delta;  // at targets: the δ of the filled sample (known once filled)
  DeltaMap limit;         // at targets: pixels whose known δ exceeds this are foreground
};

// Fills the colour of every target and sets `known` there to target_delta. Fill order:
// priority = confidence · (isophote term + a small constant, so flat regions still fill
// from their most confident front pixel). Targets that no front reaches (cut off from
// every background pixel) take the mean colour of filled 8-neighbours, grown outward; with
// nothing known at all they stay black. Deterministic.
void inpaint_exemplar(ExemplarCanvas& canvas, const ExemplarOptions& options);

}  // namespace stereocast::encoder_internal
