// The plain definition of composite() (stereocast/composite.h), which the vectorised
// version is tested against (tests/unit/test_warp_fast.cpp): the same result, bit for bit.
#pragma once

#include "stereocast/composite.h"

namespace stereocast::detail {

void composite_plain(WarpedImage& accumulated, Plane<float>& weight, const WarpedImage& next,
                     float next_weight, double same_surface_tolerance);

}  // namespace stereocast::detail
