// Procedural access units for the conformance suite, the tests and the benchmark: small,
// deterministic (integer arithmetic only for the samples), with texture detail, δ planes
// with a slant, a nearer box and a band of unknown samples.
#pragma once

#include <cstdint>

#include "stereocast/access_unit.h"

namespace stereocast::conformance {

// View `view_index` of frame `frame`: a pinhole of focal length `width` at x = 0.1·view_index.
ReferenceView make_view(int width, int height, int view_index, int frame);
// An occlusion layer for a view of make_view(): the floor continued behind the box, in a band
// `band` pixels wide inside the box's left and right edges, with a texture of its own.
OcclusionLayer make_occlusion_layer(const ReferenceView& view, int frame, int band);
// A unit of `views` views; the second and later views get a few correspondences to view 0.
AccessUnit make_unit(int width, int height, int views, std::uint64_t index, std::int64_t timestamp);

}  // namespace stereocast::conformance
