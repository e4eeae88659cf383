// Lossless texture (spec §6.2): colour transform, per-channel prediction, zstd.
#include "plane_coding.h"
#include "prediction.h"

namespace stereocast::bitstream_internal {

std::vector<std::uint8_t> encode_texture_lossless(const Image& texture,
                                                  const TexturePlaneHeader& header, int level) {
  const std::size_t n = static_cast<std::size_t>(texture.width()) * texture.height();
  const std::size_t w = static_cast<std::size_t>(texture.width());
  std::vector<std::uint8_t> planar(3 * n), residual(3 * n);
  const std::uint8_t* rgb = texture.data();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
    if (header.subtract_green) {
      planar[i] = g;
      planar[n + i] = static_cast<std::uint8_t>(r - g);
      planar[2 * n + i] = static_cast<std::uint8_t>(b - g);
    } else {
      planar[i] = r;
      planar[n + i] = g;
      planar[2 * n + i] = b;
    }
  }
  for (std::size_t c = 0; c < 3; ++c)
    residual_plane<std::uint8_t>(planar.data() + c * n, nullptr, w, n / std::max<std::size_t>(w, 1),
                                 header.predictor, residual.data() + c * n);
  return zstd_compress(residual, level);
}

ParseStatus decode_texture_lossless(std::span<const std::uint8_t> data,
                                    const TexturePlaneHeader& header, Image& texture) {
  const std::size_t w = static_cast<std::size_t>(texture.width());
  const std::size_t h = static_cast<std::size_t>(texture.height());
  const std::size_t n = w * h;  // the caller checked w, h against the limits
  std::vector<std::uint8_t> planar(3 * n);
  if (auto e = zstd_decompress_exact(data, planar)) return e;
  reconstruct_planes<std::uint8_t, 3>(planar.data(), n, w, h, header.predictor);
  std::uint8_t* rgb = texture.data();
  const std::uint8_t* p0 = planar.data();
  const std::uint8_t* p1 = p0 + n;
  const std::uint8_t* p2 = p1 + n;
  if (header.subtract_green) {
    for (std::size_t i = 0; i < n; ++i) {
      rgb[3 * i] = static_cast<std::uint8_t>(p1[i] + p0[i]);
      rgb[3 * i + 1] = p0[i];
      rgb[3 * i + 2] = static_cast<std::uint8_t>(p2[i] + p0[i]);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      rgb[3 * i] = p0[i];
      rgb[3 * i + 1] = p1[i];
      rgb[3 * i + 2] = p2[i];
    }
  }
  return std::nullopt;
}

}  // namespace stereocast::bitstream_internal
