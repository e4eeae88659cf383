// Solid procedural textures (sums of 3D sinusoids) and the view-independent shading.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "stereocast/synth.h"

namespace stereocast::synth {
namespace {

// A small counter-based generator (splitmix64): each texture owns its stream, so scenes
// are reproducible and independent of the order in which they are built.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

Vec3 uniform_direction(SplitMix64& random) {
  const double z = 2 * random.uniform() - 1;
  const double azimuth = 2 * std::numbers::pi * random.uniform();
  const double ring = std::sqrt(std::max(0.0, 1 - z * z));
  return {ring * std::cos(azimuth), ring * std::sin(azimuth), z};
}

// sin(2π·cycles) to about 1e-7 (ample for 8-bit colour), several times faster than std::sin
// with its full-range reduction: textures are evaluated at every pixel of every rendering.
// Branch-free, because the phases are random and branches would be mispredicted.
double sin_of_cycles(double cycles) {
  // Adding and removing 1.5·2⁵² rounds to the nearest integer (IEEE round-to-nearest, no
  // fast-math), for |cycles| < 2⁵¹: far beyond any scene-sized point.
  constexpr double kRoundingShift = 6755399441055744.0;
  const double r = cycles - ((cycles + kRoundingShift) - kRoundingShift);  // in [-0.5, 0.5]
  // sin(2π r) = sin(2π (±0.5 − r)): fold |r| into [0, 0.25].
  const double a = std::abs(r);
  const double x = 2 * std::numbers::pi * std::copysign(std::min(a, 0.5 - a), r);
  const double x2 = x * x;  // |x| <= π/2: Taylor to x¹¹
  return x * (1 + x2 * (-1.0 / 6 +
                        x2 * (1.0 / 120 +
                              x2 * (-1.0 / 5040 + x2 * (1.0 / 362880 + x2 * (-1.0 / 39916800))))));
}

}  // namespace

SolidTexture make_texture(const TextureSpec& spec) {
  SplitMix64 random(spec.seed);
  SolidTexture texture;
  texture.base = spec.base;
  const int n = std::max(1, spec.wave_count);
  const double ratio = spec.longest_wavelength / spec.shortest_wavelength;
  double variance_sum = 0;  // Σ over waves and channels of amplitude² / 2
  for (int k = 0; k < n; ++k) {
    const double wavelength =
        spec.shortest_wavelength * std::pow(ratio, n == 1 ? 0.0 : k / double(n - 1));
    const Vec3 dir = uniform_direction(random);
    Wave wave;
    wave.frequency = {dir.x / (wavelength * spec.stretch.x), dir.y / (wavelength * spec.stretch.y),
                      dir.z / (wavelength * spec.stretch.z)};
    wave.phase = 2 * std::numbers::pi * random.uniform();
    // Mostly luminance, some chroma. Equal amplitudes over log-spaced wavelengths give
    // equal energy per octave, roughly the spectrum of natural images.
    wave.amplitude = {0.75 + random.uniform() - 0.5, 0.75 + random.uniform() - 0.5,
                      0.75 + random.uniform() - 0.5};
    const Colour& a = wave.amplitude;
    variance_sum += (a.r * a.r + a.g * a.g + a.b * a.b) / 2;
    texture.waves.push_back(wave);
  }
  // Scale so that the mean per-channel standard deviation is spec.contrast.
  const double scale = spec.contrast / std::sqrt(variance_sum / 3);
  for (Wave& wave : texture.waves) {
    wave.amplitude = {wave.amplitude.r * scale, wave.amplitude.g * scale, wave.amplitude.b * scale};
  }
  return texture;
}

Colour evaluate(const SolidTexture& texture, const Vec3& X) {
  Colour c = texture.base;
  for (const Wave& wave : texture.waves) {
    const double s = sin_of_cycles(dot(wave.frequency, X) + wave.phase * (0.5 / std::numbers::pi));
    c.r += wave.amplitude.r * s;
    c.g += wave.amplitude.g * s;
    c.b += wave.amplitude.b * s;
  }
  return c;
}

Colour shade(const Scene& scene, const Hit& hit) {
  // Two-sided Lambert with a strong ambient term: shape cues without dark regions, and a
  // function of the surface point alone, so every view sees the same colour.
  constexpr double kAmbient = 0.72, kDiffuse = 0.28;
  const double light = kAmbient + kDiffuse * std::abs(dot(hit.normal, scene.light_direction));
  const Surface& surface = scene.surfaces[hit.surface];
  const Colour c = surface.photo ? evaluate(*surface.photo, hit.point, hit.normal)
                                 : evaluate(surface.texture, hit.point);
  return {c.r * light, c.g * light, c.b * light};
}

}  // namespace stereocast::synth
