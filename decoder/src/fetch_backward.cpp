// The plain definition of the backward colour fetch (fetch_backward.h), in double precision.
#include "fetch_backward.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "back_projection.h"
#include "resample.h"

namespace stereocast::detail::plain {

void fetch_backward(std::span<const FetchSource> sources, const View& desired, double visibility_px,
                    FetchFilter filter, WarpedImage& out) {
  std::vector<BackProjection> projections;
  for (const FetchSource& s : sources) projections.emplace_back(*s.reference, desired);
  for (int y = 0; y < desired.height(); ++y) {
    for (int x = 0; x < desired.width(); ++x) {
      const float delta_prime = out.delta.at(x, y);
      if (!is_known_delta(delta_prime) || out.holes.at(x, y)) continue;
      std::array<double, 3> sum{0, 0, 0};
      double total = 0;
      for (std::size_t i = 0; i < sources.size(); ++i) {
        const BackProjection& projection = projections[i];
        double u, v;
        if (!projection.locate(x, y, delta_prime, u, v)) continue;
        if (!projection.sees(x, y, u, v, visibility_px)) continue;
        const Image& texture = sources[i].reference->colour();
        const std::array<float, 3> rgb = filter == FetchFilter::kBicubic
                                             ? sample_bicubic(texture, u, v)
                                             : sample_bilinear(texture, u, v);
        for (int c = 0; c < 3; ++c) sum[c] += sources[i].weight * rgb[c];
        total += sources[i].weight;
      }
      if (!(total > 0)) continue;
      for (int c = 0; c < 3; ++c)
        out.colour.at(x, y, c) = std::uint8_t(std::clamp(std::lround(sum[c] / total), 0L, 255L));
    }
  }
}

}  // namespace stereocast::detail::plain
