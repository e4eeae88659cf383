// Full-resolution refinement of disparities upsampled from a coarser level: a local census
// search in a narrow band around the prior, which keeps the cost linear in the pixel count
// whatever the disparity range.
#pragma once

#include "census_cost.h"

namespace stereocast::encoder_internal {

// Twice the coarse disparities, bilinearly interpolated to `width` x `height` (coarse pixel
// centres sit at fine (2i + 0.5, 2j + 0.5)).
DisparityMap upsample_twice(const DisparityMap& coarse, int width, int height);

// For each pixel of `self`, the disparity round(prior) + k, |k| <= band, minimising the
// census distance to the other view summed over a (2·window + 1)² box (every pixel of the
// box compared at the same offset k from its own prior), refined by a parabola. `sign`:
// kLeftSign when `self` is the left view, kRightSign for the right one (stereo_side.h).
DisparityMap refine_in_band(const CensusImage& self, const CensusImage& other,
                            const DisparityMap& prior, float sign, int band, int window,
                            int threads);
// The definition, box sums taken tap by tap for each pixel and candidate; refine_in_band
// takes them from prefix sums along rows and adds whole rows for the vertical half (loops
// the compiler vectorizes). Integer sums, so the two are equal (the tests check it).
DisparityMap refine_in_band_reference(const CensusImage& self, const CensusImage& other,
                                      const DisparityMap& prior, float sign, int band, int window,
                                      int threads);

}  // namespace stereocast::encoder_internal
