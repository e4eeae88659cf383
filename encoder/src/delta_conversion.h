// Disparity of a rectified pair to generalized disparity for one of its views.
#pragma once

#include "disparity_types.h"
#include "stereocast/camera.h"

namespace stereocast::encoder_internal {

// δ = D·|U| / baseline at every pixel (spec/conventions.md, "Generalized disparity δ"); NaN stays
// NaN, and negative disparities (behind the rig, i.e. noise) become 0, a point at infinity.
DeltaMap delta_from_pair_disparity(const View& view, const DisparityMap& disparity,
                                   double baseline);

}  // namespace stereocast::encoder_internal
