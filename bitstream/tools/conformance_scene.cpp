#include "conformance_scene.h"

#include <string>

namespace stereocast::conformance {
namespace {

std::uint32_t hash(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

}  // namespace

ReferenceView make_view(int width, int height, int view_index, int frame) {
  const double baseline = 0.1 * view_index;
  Result<View> view = View::pinhole(width, height, width, Vec3{baseline, 0, 0});
  ReferenceView rv{"cam" + std::to_string(view_index),
                   *view,
                   Image(width, height, 3),
                   DeltaMap(width, height),
                   {},
                   std::nullopt};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const bool box =
          x > width / 3 + frame && x < width / 2 + frame && y > height / 4 && y < (3 * height) / 4;
      const std::uint32_t noise = hash(std::uint32_t(x) * 7919u + std::uint32_t(y) * 104729u +
                                       std::uint32_t(frame) * 31u + std::uint32_t(view_index));
      const int checker = ((x / 8 + y / 8) & 1) * 40;
      rv.texture.at(x, y, 0) = std::uint8_t((x * 255 / width + checker + (noise & 7)) & 255);
      rv.texture.at(x, y, 1) =
          std::uint8_t((y * 255 / height + (box ? 90 : 0) + ((noise >> 3) & 7)) & 255);
      rv.texture.at(x, y, 2) =
          std::uint8_t((128 + checker - (box ? 60 : 0) + ((noise >> 6) & 3)) & 255);
      // δ = 1/Z: a floor slanting from Z = 8 (top) to Z = 2 (bottom), a box at Z = 1.5.
      float delta = 1.0f / (8.0f - 6.0f * float(y) / float(height));
      if (box) delta = 1.0f / 1.5f;
      if (x < 3 && y % 5 == 0) delta = kUnknownDelta;  // an occlusion band at the left edge
      rv.delta.at(x, y) = delta;
    }
  return rv;
}

OcclusionLayer make_occlusion_layer(const ReferenceView& rv, int frame, int band) {
  const int width = rv.view.width(), height = rv.view.height();
  OcclusionLayer layer{Image(width, height, 3), DeltaMap(width, height, 1, kUnknownDelta)};
  const int left = width / 3 + frame + 1, right = width / 2 + frame - 1;  // the box's columns
  for (int y = height / 4 + 1; y < (3 * height) / 4; ++y)
    for (int x = left; x <= right; ++x) {
      if (x - left >= band && right - x >= band) continue;
      const std::uint32_t noise = hash(std::uint32_t(x) * 31u + std::uint32_t(y) * 7u);
      layer.colour.at(x, y, 0) = std::uint8_t(40 + ((x / 4 + y / 4) & 1) * 120 + (noise & 15));
      layer.colour.at(x, y, 1) = std::uint8_t(200 - 2 * y);
      layer.colour.at(x, y, 2) = std::uint8_t(60 + 3 * x);
      layer.delta.at(x, y) = 1.0f / (8.0f - 6.0f * float(y) / float(height));
    }
  return layer;
}

AccessUnit make_unit(int width, int height, int views, std::uint64_t index,
                     std::int64_t timestamp) {
  AccessUnit unit;
  unit.index = index;
  unit.timestamp = timestamp;
  for (int v = 0; v < views; ++v) {
    unit.views.push_back(make_view(width, height, v, static_cast<int>(index)));
    if (v > 0)
      for (int k = 0; k < 4; ++k)
        unit.views.back().correspondences.push_back(
            {float(10 + 8 * k), float(12 + 5 * k), 0, float(12 + 8 * k), float(12 + 5 * k)});
  }
  return unit;
}

}  // namespace stereocast::conformance
