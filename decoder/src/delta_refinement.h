// Refining a desired view's δ' by photo-consistency between two references.
//
// An encoder's δ is an estimate; where it is off by a pixel or two, the references sampled at
// a desired pixel's back-projections show different things, and any blend of them is blurred
// or doubled. The desired view can check its own surface: at the right δ', two references
// that both see the surface agree in colour there. So each δ' is searched over a few
// hypotheses around its value (steps of a fixed parallax between the two references), and
// the one whose windowed colour disagreement is smallest is kept. The search is local (a
// few pixels), so it corrects estimation error without replacing the transmitted geometry.
#pragma once

#include "stereocast/composite.h"

namespace stereocast::detail {

// Refines `delta` (a desired view's δ', NaN = unknown, left alone) in place from references
// `a` and `b`: pixels whose back-projection falls outside either reference keep their δ'.
// `scratch` keeps its storage between calls.
void refine_delta_by_photo_consistency(const Reference& a, const Reference& b, const View& desired,
                                       const DeltaRefinementOptions& options, DeltaMap& delta,
                                       SynthesisScratch& scratch);

}  // namespace stereocast::detail
