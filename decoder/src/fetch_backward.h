// The backward colour fetch of synthesize_view() (ColourFetch::kBackwardBicubic and
// kBackwardBilinear): the forward warps have given every desired pixel its surface (δ'); its
// colour is read back from every reference that sees that surface, at the surface's exact
// position there, bicubically or bilinearly, and blended by the references' weights. Internal
// to the decoder.
//
// Two twins, as for the warp kernels (warp_kernels.h): the plain definition in double
// precision (fetch_backward.cpp) and a fast one in single precision whose location and
// visibility passes are row kernels compiled per CPU level, and whose taps are gathered eight
// pixels at a time where the CPU has AVX2 (fetch_backward_fast.cpp), or read sixteen at a time
// from windows of the texture where it has AVX-512 VBMI (fetch_window.cpp);
// tests/unit/test_warp_fast.cpp checks the fast one against the plain one at every level.
#pragma once

#include <span>

#include "stereocast/warp.h"

namespace stereocast::detail {

// How a texture is read between its pixel centres (edge pixels repeated beyond the border):
// Keys' cubic convolution (a = −0.5, resample.h), or bilinear interpolation.
enum class FetchFilter { kBicubic, kBilinear };

// A reference's part in the fetch: its blending weight (> 0).
struct FetchSource {
  const Reference* reference;
  double weight;
};

// Replaces the colour of every pixel of `out` that is covered (not a hole) with a known δ'
// by the weighted blend of what the sources that see its surface show there: a source sees it
// when its own δ at its sample nearest the surface's position, warped back, lands within
// `visibility_px` of the pixel (BackProjection::sees). A pixel no source sees keeps its colour;
// so do the holes (their δ' is a guess, and texture fetched with it measured worse than the
// fill).
using FetchBackward = void (*)(std::span<const FetchSource> sources, const View& desired,
                               double visibility_px, FetchFilter filter, WarpedImage& out);

namespace plain {
void fetch_backward(std::span<const FetchSource> sources, const View& desired, double visibility_px,
                    FetchFilter filter, WarpedImage& out);
}  // namespace plain
namespace fast {
void fetch_backward(std::span<const FetchSource> sources, const View& desired, double visibility_px,
                    FetchFilter filter, WarpedImage& out);
}  // namespace fast

}  // namespace stereocast::detail
