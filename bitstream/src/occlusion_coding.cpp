// Occlusion layers (spec §8.2). A layer is sparse, a band along the view's depth edges, so
// only its present samples are coded; each predicts from the previous present one, which
// along a band is usually its left neighbour on the same surface.
#include <cmath>

#include "plane_coding.h"
#include "prediction.h"

namespace stereocast::bitstream_internal {
namespace {

DeltaPlaneHeader mapping_of(const OcclusionLayerHeader& h) {
  DeltaPlaneHeader d;
  d.offset = h.offset;
  d.step = h.step;
  return d;
}

ParseError failed(const std::string& what) { return {StreamErrorId::kPlaneDecodeFailed, what}; }

}  // namespace

std::vector<std::uint8_t> encode_occlusion_layer(const OcclusionLayer& layer,
                                                 const OcclusionLayerHeader& header, int level) {
  const std::size_t n = layer.delta.size();
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) k += !std::isnan(layer.delta.data()[i]);
  std::vector<std::uint8_t> raw(mask_bytes(n) + 5 * k, 0);
  std::uint8_t* const colour = raw.data() + mask_bytes(n);  // k R, then k G, then k B
  std::uint8_t* const low = colour + 3 * k;
  std::uint8_t* const high = low + k;
  const DeltaPlaneHeader mapping = mapping_of(header);
  std::uint8_t previous[3] = {0, 0, 0};
  std::uint16_t previous_code = 0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float d = layer.delta.data()[i];
    if (std::isnan(d)) continue;
    set_mask_bit(raw.data(), i);
    for (int c = 0; c < 3; ++c) {
      const std::uint8_t v = layer.colour.data()[3 * i + static_cast<std::size_t>(c)];
      colour[static_cast<std::size_t>(c) * k + j] = static_cast<std::uint8_t>(v - previous[c]);
      previous[c] = v;
    }
    const std::uint16_t code = code_of_delta(mapping, d);
    const std::uint16_t z = zigzag(static_cast<std::uint16_t>(code - previous_code));
    previous_code = code;
    low[j] = static_cast<std::uint8_t>(z & 0xFF);
    high[j] = static_cast<std::uint8_t>(z >> 8);
    ++j;
  }
  return zstd_compress(raw, level);
}

std::vector<std::uint8_t> occlusion_layer_payload(const OcclusionLayer& layer,
                                                  double requested_step, int level) {
  const DeltaPlaneHeader q =
      choose_delta_quantisation(layer.delta, requested_step, Predictor::kNone);
  OcclusionLayerHeader h;
  h.width = static_cast<std::uint32_t>(layer.delta.width());
  h.height = static_cast<std::uint32_t>(layer.delta.height());
  h.offset = q.offset;
  h.step = q.step;
  return write_occlusion_layer(h, encode_occlusion_layer(layer, h, level));
}

ParseStatus decode_occlusion_layer(std::span<const std::uint8_t> data,
                                   const OcclusionLayerHeader& header, const DeltaMap& main,
                                   double main_step, OcclusionLayer& layer,
                                   std::uint64_t& samples) {
  const std::size_t w = static_cast<std::size_t>(main.width());
  const std::size_t n = main.size();
  if (header.width != w || header.height != static_cast<std::size_t>(main.height()))
    return failed(std::to_string(header.width) + "x" + std::to_string(header.height) +
                  ", its view is " + std::to_string(w) + "x" + std::to_string(main.height()));
  // Bounded by the view's size, which the reader checked against its limits.
  std::uint64_t declared = 0;
  if (auto e = check_zstd_frame_within(data, occlusion_raw_max_bytes(n), declared)) return e;
  if (declared < mask_bytes(n)) return failed("content shorter than the presence mask");
  std::vector<std::uint8_t> raw(declared);
  if (auto e = zstd_decompress_exact(data, raw)) return e;
  const std::uint8_t* const mask = raw.data();
  if (!mask_padding_clear(mask, n)) return failed("presence mask padding bits not 0");
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) k += mask_bit(mask, i);
  if (declared != mask_bytes(n) + 5 * k)
    return failed("content of " + std::to_string(declared) + " bytes for " + std::to_string(k) +
                  " samples (needs " + std::to_string(mask_bytes(n) + 5 * k) + ")");
  const std::uint8_t* const colour = mask + mask_bytes(n);
  const std::uint8_t* const low = colour + 3 * k;
  const std::uint8_t* const high = low + k;
  const DeltaPlaneHeader mapping = mapping_of(header);
  layer.colour = Image(main.width(), main.height(), 3);
  layer.delta = DeltaMap(main.width(), main.height(), 1, kUnknownDelta);
  std::uint8_t value[3] = {0, 0, 0};
  std::uint16_t code = 0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!mask_bit(mask, i)) continue;
    for (std::size_t c = 0; c < 3; ++c) {
      value[c] = static_cast<std::uint8_t>(value[c] + colour[c * k + j]);
      layer.colour.data()[3 * i + c] = value[c];
    }
    code = static_cast<std::uint16_t>(
        code + unzigzag(static_cast<std::uint16_t>(low[j] | (high[j] << 8))));
    ++j;
    const float d = delta_of_code(mapping, code);
    const float m = main.data()[i];
    const auto at = [&] {
      return "(" + std::to_string(i % w) + ", " + std::to_string(i / w) + ")";
    };
    if (std::isnan(m)) return failed("a sample at " + at() + " where the view's δ is unknown");
    // In front of the main surface by more than both planes' quantisation can explain.
    if (main_step > 0 &&
        double(d) > double(m) + main_step + header.step + std::ldexp(double(m), -20))
      return failed("the sample at " + at() + " lies in front of the view's surface (δ " +
                    std::to_string(d) + " against " + std::to_string(m) + ")");
    layer.delta.data()[i] = d;
  }
  samples = k;
  return std::nullopt;
}

}  // namespace stereocast::bitstream_internal
