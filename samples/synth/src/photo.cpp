// Photographs as surface textures: planar projection in the surface's frame, mirrored tiling,
// bilinear sampling.
#include <algorithm>
#include <cassert>
#include <cmath>

#include "stereocast/synth.h"

namespace stereocast::synth {
namespace {

// Pixel coordinate u (centres at integers) folded into [-0.5, size - 0.5] by mirroring at
// the image's edges: the tiled photo is continuous, so a tile boundary is no edge to code.
double mirrored(double u, int size) {
  const double period = 2.0 * size;
  double r = std::fmod(u + 0.5, period);
  if (r < 0) r += period;
  if (r > size) r = period - r;
  return r - 0.5;
}

Colour bilinear(const Image& image, double u, double v) {
  const int w = image.width(), h = image.height();
  const double x = mirrored(u, w), y = mirrored(v, h);
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  const int xa = std::clamp(x0, 0, w - 1), xb = std::clamp(x0 + 1, 0, w - 1);
  const int ya = std::clamp(y0, 0, h - 1), yb = std::clamp(y0 + 1, 0, h - 1);
  double c[3];
  for (int k = 0; k < 3; ++k) {
    const double top = (1 - fx) * image.at(xa, ya, k) + fx * image.at(xb, ya, k);
    const double bottom = (1 - fx) * image.at(xa, yb, k) + fx * image.at(xb, yb, k);
    c[k] = ((1 - fy) * top + fy * bottom) / 255.0;
  }
  return {c[0], c[1], c[2]};
}

}  // namespace

Colour evaluate(const PhotoTexture& photo, const Vec3& X, const Vec3& normal) {
  assert(photo.image && !photo.image->empty() && photo.image->channels() == 3);
  const Mat3 to_frame = photo.axes.transposed();
  const Vec3 p = to_frame * (X - photo.origin);
  const Vec3 n = to_frame * normal;
  // Project along the frame axis nearest to the normal; the photo's rows follow the frame's
  // y axis where it lies in the face (world y points down, as image rows do).
  const double ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
  double u = p.x, v = p.y;  // a face across z
  if (ax >= ay && ax >= az)
    u = p.z, v = p.y;
  else if (ay >= az)
    u = p.x, v = p.z;
  // The photo's centre at the origin: a surface smaller than a tile shows no mirror seam.
  const Image& image = *photo.image;
  return bilinear(image, u / photo.texel + 0.5 * (image.width() - 1),
                  v / photo.texel + 0.5 * (image.height() - 1));
}

}  // namespace stereocast::synth
