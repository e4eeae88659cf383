// Sampling a reference texture between its pixel centres, for the backward fetch of view
// synthesis: the forward warp decides where each desired pixel's surface is, the texture is
// then read at that surface's position in the reference with a proper interpolator.
#pragma once

#include <array>

#include "stereocast/image.h"

namespace stereocast::detail {

// Keys' cubic convolution (a = −0.5, Catmull-Rom) of the RGB texture at (u, v), pixel
// centres at integers, edge pixels repeated beyond the border. Not clamped: the caller
// rounds and clamps once after blending.
std::array<float, 3> sample_bicubic(const Image& texture, double u, double v);

// Bilinear interpolation at (u, v), edge pixels repeated beyond the border.
std::array<float, 3> sample_bilinear(const Image& texture, double u, double v);

}  // namespace stereocast::detail
