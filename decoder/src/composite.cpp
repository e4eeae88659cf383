#include "stereocast/composite.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "warp_kernels.h"

namespace stereocast {

void composite_nearer(WarpedImage& primary, const WarpedImage& secondary,
                      double same_surface_tolerance) {
  assert(primary.colour.same_size(secondary.colour));
  const double keep_factor = 1.0 + same_surface_tolerance;
  for (int y = 0; y < primary.colour.height(); ++y) {
    for (int x = 0; x < primary.colour.width(); ++x) {
      if (secondary.holes.at(x, y)) continue;
      const float d2 = secondary.delta.at(x, y);
      if (!primary.holes.at(x, y) && !(d2 > keep_factor * primary.delta.at(x, y))) continue;
      detail::paint_pixel(primary, x, y, &secondary.colour.at(x, y), d2);
    }
  }
}

void fill_holes_from_background(WarpedImage& image) {
  const int W = image.colour.width();
  std::vector<int> left(W), right(W);
  for (int y = 0; y < image.colour.height(); ++y) {
    const std::uint8_t* holes = image.holes.row(y);
    // left[x] / right[x]: the nearest covered pixel at or before / at or after x, or -1.
    for (int x = 0, last = -1; x < W; ++x) left[x] = last = holes[x] ? last : x;
    for (int x = W - 1, last = -1; x >= 0; --x) right[x] = last = holes[x] ? last : x;
    for (int x = 0; x < W; ++x) {
      if (!holes[x]) continue;
      const int l = left[x], r = right[x];
      if (l < 0 && r < 0) continue;  // an empty row stays empty
      int source = l < 0 ? r : l;
      if (l >= 0 && r >= 0 && image.delta.at(r, y) < image.delta.at(l, y)) source = r;
      for (int c = 0; c < 3; ++c) image.colour.at(x, y, c) = image.colour.at(source, y, c);
      image.delta.at(x, y) = image.delta.at(source, y);
    }
  }
}

void synthesize_view(std::span<const Reference* const> references, const View& desired,
                     const WarpOptions& options, WarpedImage& out, WarpedImage& scratch) {
  std::vector<const Reference*> by_distance(references.begin(), references.end());
  std::stable_sort(by_distance.begin(), by_distance.end(), [&](const Reference* a, const Reference* b) {
    return norm(a->view().C() - desired.C()) < norm(b->view().C() - desired.C());
  });
  if (by_distance.empty()) {
    out.reset(desired.width(), desired.height());
    return;
  }
  warp_into(*by_distance.front(), desired, options, out);
  for (std::size_t i = 1; i < by_distance.size(); ++i) {
    warp_into(*by_distance[i], desired, options, scratch);
    composite_nearer(out, scratch);
  }
  fill_holes_from_background(out);
}

}  // namespace stereocast
