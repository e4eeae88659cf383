// Plane coding (spec §6-7): lossless texture (prediction + zstd), JPEG texture, quantised δ.
// Encoders are used by the writer only; decoders check every size against the view's before
// writing a sample and return a ParseError (plane_decode_failed) instead of failing hard.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "stereocast/access_unit.h"
#include "stereocast/image.h"
#include "syntax.h"

namespace stereocast::bitstream_internal {

// The bit masks of spec §7.1 (unknown δ) and §8.2 (layer presence): sample i is bit
// 7 − (i mod 8) of byte ⌊i / 8⌋, most significant bit first; bits past the last sample are 0.
inline std::size_t mask_bytes(std::size_t n) { return (n + 7) / 8; }
inline bool mask_bit(const std::uint8_t* mask, std::size_t i) {
  return (mask[i / 8] >> (7 - i % 8)) & 1u;
}
inline void set_mask_bit(std::uint8_t* mask, std::size_t i) {
  mask[i / 8] = static_cast<std::uint8_t>(mask[i / 8] | (0x80u >> (i % 8)));
}
inline bool mask_padding_clear(const std::uint8_t* mask, std::size_t n) {
  return n % 8 == 0 || (mask[n / 8] & (0xFFu >> (n % 8))) == 0;
}

// zstd single frame with its content size declared (spec §6.3).
std::vector<std::uint8_t> zstd_compress(std::span<const std::uint8_t> raw, int level);
// Checks, without decoding, that `frame` is one zstd frame declaring `expected` bytes: run
// before the plane is allocated, so a small chunk cannot make the reader allocate much.
ParseStatus check_zstd_frame(std::span<const std::uint8_t> frame, std::uint64_t expected);
// The same for content of variable size: the frame must declare at most `most` bytes, which
// it returns in `declared`.
ParseStatus check_zstd_frame_within(std::span<const std::uint8_t> frame, std::uint64_t most,
                                    std::uint64_t& declared);
// Decodes a frame that must declare exactly `expected` bytes and fill `span` completely.
ParseStatus zstd_decompress_exact(std::span<const std::uint8_t> frame, std::span<std::uint8_t> out);

std::vector<std::uint8_t> encode_texture_lossless(const Image& texture,
                                                  const TexturePlaneHeader& header, int level);
ParseStatus decode_texture_lossless(std::span<const std::uint8_t> data,
                                    const TexturePlaneHeader& header, Image& texture);

// JPEG through libjpeg(-turbo): baseline, 3 components, 4:2:0.
std::vector<std::uint8_t> encode_texture_jpeg(const Image& texture, int quality);
// The marker structure of spec §6.3 (SOI, tables, one SOF0/SOF1 frame of the view's size with
// 3 components, sequential scans coding each component once, restart markers in sequence and
// as many as the scans need, EOI last), checked without decoding.
ParseStatus check_jpeg_structure(std::span<const std::uint8_t> data, std::uint32_t width,
                                 std::uint32_t height);
// `texture` must already have the view's size: the JPEG's size must match it exactly.
ParseStatus decode_texture_jpeg(std::span<const std::uint8_t> data, Image& texture);

// The writer's quantisation: offset = min known δ, step = max(requested, range / 65535).
DeltaPlaneHeader choose_delta_quantisation(const DeltaMap& delta, double requested_step,
                                           Predictor predictor);
std::vector<std::uint8_t> encode_delta(const DeltaMap& delta, const DeltaPlaneHeader& header,
                                       int level);
// `delta` must already have the view's size. Counts unknown samples.
// Raw (pre-zstd) sizes of lossless planes of n samples.
inline std::uint64_t texture_raw_bytes(std::uint64_t n) { return 3 * n; }
inline std::uint64_t delta_raw_bytes(std::uint64_t n) { return mask_bytes(n) + 2 * n; }
ParseStatus decode_delta(std::span<const std::uint8_t> data, const DeltaPlaneHeader& header,
                         DeltaMap& delta, std::uint64_t& unknown_samples);
// Occlusion layers (spec §8.2): a presence mask, then colour and δ-code residuals of the
// present samples only, each against the previous present sample in raster order.
std::vector<std::uint8_t> encode_occlusion_layer(const OcclusionLayer& layer,
                                                 const OcclusionLayerHeader& header, int level);
// The whole occl payload, quantised as a DLTA of the same requested step (§7.3).
std::vector<std::uint8_t> occlusion_layer_payload(const OcclusionLayer& layer,
                                                  double requested_step, int level);
// The largest content of a layer of n samples (every sample present).
inline std::uint64_t occlusion_raw_max_bytes(std::uint64_t n) { return mask_bytes(n) + 5 * n; }
// `main` is the view's decoded δ plane, which fixes the layer's size. With `main_step` > 0
// (a profile-0 plane, whose error is bounded) every sample must lie behind the main δ within
// the tolerance of spec §8.2; with 0 only where main δ is known. Counts the samples.
ParseStatus decode_occlusion_layer(std::span<const std::uint8_t> data,
                                   const OcclusionLayerHeader& header, const DeltaMap& main,
                                   double main_step, OcclusionLayer& layer, std::uint64_t& samples);

// δ of a code (spec §7.2): float32(offset + step·code), evaluated in binary64 without fusion.
float delta_of_code(const DeltaPlaneHeader& header, std::uint16_t code);
// The writer's code of a known δ: the nearest, clamped to 0..65535.
inline std::uint16_t code_of_delta(const DeltaPlaneHeader& header, float delta) {
  const long long c = std::llround((double(delta) - header.offset) / header.step);
  return static_cast<std::uint16_t>(std::clamp(c, 0LL, 65535LL));
}

}  // namespace stereocast::bitstream_internal
