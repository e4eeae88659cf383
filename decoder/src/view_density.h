// Synthesising a magnified view at the references' own sampling density.
//
// A 450x375 reference shown on a 1080p screen covers each of its pixels with m x m desired
// pixels. The forward warps then spend almost all their time rasterising cells m pixels
// wide, and what they rasterise is a linear interpolation between the reference's samples:
// the surfaces carry no detail finer than one reference pixel. So the forward part (which
// surface each pixel shows, its δ', the forward colours, hole filling) is done on a view
// k = floor(m) times coarser in each direction and brought back up, and the colour is still
// read back at every desired pixel (SynthesisOptions::fetch). The δ' of a coarse pixel is the
// δ' of the same ray in the desired view (the coarse view's P is the desired P times a pixel
// scaling), so nothing is converted on the way up.
#pragma once

#include <span>

#include "stereocast/warp.h"

namespace stereocast::detail {

// The coarsening factor for `desired` from `references`: per reference, the linear
// magnification of its samples in the desired view, the smaller singular value of the warp's
// Jacobian (a fronto-parallel patch at the sample's δ), at the least magnified tenth of the
// samples of a 32x32 grid that land in view; the smallest over the references, rounded down,
// within 1..max_factor. 1 where fewer than 16 samples of a reference land in view.
int density_factor(std::span<const Reference* const> references, const View& desired,
                   int max_factor);

// `desired` with pixels k times larger: pixel (u, v) is the k x k block whose centre is
// desired pixel (k·u + (k − 1)/2, k·v + (k − 1)/2); ceil(width / k) x ceil(height / k).
View coarser_view(const View& desired, int k);

// `coarse` (synthesised for coarser_view(desired, k)) up to `out`, W x H (desired's size).
// Each pixel takes the bilinear blend of the four coarse pixels around it where their δ' lie
// within `same_surface` (relative) of one another. Where they do not, a surface edge runs
// between them: the pixel shows the nearer surface where its samples hold at least half the
// bilinear weight, else what lies behind (the edge follows the iso-line of that weight, to a
// fraction of a coarse pixel, not the coarse pixels' borders). The hole flag (what no warp
// covered) is the nearest coarse pixel's.
void upsample_forward(const WarpedImage& coarse, int k, double same_surface, int W, int H,
                      WarpedImage& out);

}  // namespace stereocast::detail
