// Exposure compensation between reference views: cameras of one rig rarely agree exactly on
// brightness, and a blend of two references would show a seam where one takes over.
#pragma once

#include <array>
#include <span>

#include "stereocast/warp.h"

namespace stereocast {

// Per channel: corrected = gain · value + offset.
struct ExposureCorrection {
  std::array<double, 3> gain{1, 1, 1};
  std::array<double, 3> offset{0, 0, 0};
  long samples = 0;  // co-visible samples the fit used (0: too few, identity)
};

// Fits the correction that maps `other`'s colours onto `anchor`'s where both see the same
// surface: `other` is warped into `anchor`'s view, and samples whose warped δ' agrees with
// the anchor's δ to 1% (and whose 3x3 neighbourhood does too, away from edges) are fitted by
// least squares, twice, the second time without the samples beyond 3 sigma. Fewer than
// `min_samples` co-visible samples give the identity. Only the references are used, never a
// view being synthesised.
ExposureCorrection fit_exposure(const Reference& anchor, const Reference& other,
                                long min_samples = 1000);

// `reference` with the correction applied to its texture (rounded, clamped to 0..255).
Reference apply_exposure(const Reference& reference, const ExposureCorrection& correction);
// The same in place: the texture is corrected where it is and δ moved, not copied (at 1080p
// 14 MB a unit that the copy would write).
Reference apply_exposure(Reference&& reference, const ExposureCorrection& correction);

// Every pixel of an RGB image through `correction`, each channel rounded to the nearest level
// and clamped to [0, 255] (the texture part of apply_exposure).
void correct_colours(const ExposureCorrection& correction, Image& image);

// The mapping back from the common exposure (the one every corrected texture shares) to the
// exposure interpolated at a desired view: `applied[i]` is the correction reference i's
// texture carries, `weights[i]` (>= 0, not all 0) how much reference i counts at the desired
// view. A camera between two references is taken to expose between them, as a rig whose
// exposure drifts along the baseline does; the result is Σ wᵢ·applied[i]⁻¹ / Σ wᵢ, again a
// gain and offset per channel. Uses the references' fit only, never the desired view.
ExposureCorrection exposure_at_view(std::span<const ExposureCorrection> applied,
                                    std::span<const double> weights);

// Applies `correction` to one colour value of channel `c` (not rounded or clamped).
inline double corrected(const ExposureCorrection& correction, int c, double value) {
  return correction.gain[c] * value + correction.offset[c];
}

}  // namespace stereocast
