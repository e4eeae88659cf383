#include "stereocast/composite.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "warp_kernels.h"

namespace stereocast {

void composite(WarpedImage& accumulated, Plane<float>& weight, const WarpedImage& next,
               float next_weight, double same_surface_tolerance) {
  assert(accumulated.colour.same_size(next.colour) && accumulated.colour.same_size(weight));
  const float nearer = float(1.0 + same_surface_tolerance);
  for (int y = 0; y < accumulated.colour.height(); ++y) {
    for (int x = 0; x < accumulated.colour.width(); ++x) {
      if (next.holes.at(x, y)) continue;
      const float d_next = next.delta.at(x, y);
      float& w = weight.at(x, y);
      if (!accumulated.holes.at(x, y)) {
        const float d_acc = accumulated.delta.at(x, y);
        if (d_acc > nearer * d_next) continue;  // what is there is nearer
        if (!(d_next > nearer * d_acc)) {       // one surface: blend
          const float f = next_weight / (w + next_weight);
          std::uint8_t* c = &accumulated.colour.at(x, y);
          const std::uint8_t* n = &next.colour.at(x, y);
          for (int k = 0; k < 3; ++k) c[k] = std::uint8_t(std::lround(c[k] + f * (n[k] - c[k])));
          accumulated.delta.at(x, y) = d_acc + f * (d_next - d_acc);
          w += next_weight;
          continue;
        }
      }
      detail::paint_pixel(accumulated, x, y, &next.colour.at(x, y), d_next);
      w = next_weight;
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
                     const WarpOptions& options, WarpedImage& out, SynthesisScratch& scratch) {
  std::vector<const Reference*> by_distance(references.begin(), references.end());
  const auto distance = [&](const Reference* r) { return norm(r->view().C() - desired.C()); };
  std::stable_sort(by_distance.begin(), by_distance.end(),
                   [&](const Reference* a, const Reference* b) { return distance(a) < distance(b); });
  // 1 / distance, bounded where a reference sits at the eye.
  const auto blend_weight = [&](const Reference* r) { return float(1.0 / std::max(distance(r), 1e-9)); };
  if (by_distance.empty()) {
    out.reset(desired.width(), desired.height());
    return;
  }
  warp_into(*by_distance.front(), desired, options, out);
  if (!scratch.weight.same_size(out.colour)) scratch.weight = Plane<float>(desired.width(), desired.height());
  scratch.weight.fill(blend_weight(by_distance.front()));
  for (std::size_t i = 1; i < by_distance.size(); ++i) {
    warp_into(*by_distance[i], desired, options, scratch.warped);
    composite(out, scratch.weight, scratch.warped, blend_weight(by_distance[i]));
  }
  fill_holes_from_background(out);
}

}  // namespace stereocast
