// δ planes (spec §7): 16-bit codes δ = offset + step·code, an unknown mask, prediction on
// the codes, residuals split into low and high bytes, one zstd frame.
#include <cmath>
#include <limits>

#include "plane_coding.h"
#include "prediction.h"

namespace stereocast::bitstream_internal {
namespace {}  // namespace

float delta_of_code(const DeltaPlaneHeader& h, std::uint16_t code) {
  // Two separately rounded binary64 operations, then one rounding to binary32.
  volatile double product = h.step * static_cast<double>(code);
  return static_cast<float>(h.offset + product);
}

DeltaPlaneHeader choose_delta_quantisation(const DeltaMap& delta, double requested_step,
                                           Predictor predictor) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < delta.size(); ++i) {
    const float d = delta.data()[i];
    if (std::isnan(d)) continue;
    lo = std::min(lo, double(d));
    hi = std::max(hi, double(d));
  }
  DeltaPlaneHeader h;
  h.predictor = predictor;
  if (!(lo <= hi)) return h;  // every sample unknown: offset 0, step 1
  h.offset = lo;
  const double range_step = (hi - lo) / 65535.0;
  h.step = std::max(requested_step, range_step);
  if (!(h.step > 0)) h.step = requested_step > 0 ? requested_step : 1.0;
  // Round-off could put the maximum one code past 65535: widen by one ulp-sized margin.
  while (std::llround((hi - lo) / h.step) > 65535) h.step = std::nextafter(h.step, 1e300);
  return h;
}

std::vector<std::uint8_t> encode_delta(const DeltaMap& delta, const DeltaPlaneHeader& header,
                                       int level) {
  const std::size_t w = static_cast<std::size_t>(delta.width());
  const std::size_t h = static_cast<std::size_t>(delta.height());
  const std::size_t n = w * h;
  std::vector<std::uint16_t> codes(n), residual(n);
  std::vector<std::uint8_t> unknown(n), raw(mask_bytes(n) + 2 * n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const float d = delta.data()[i];
    unknown[i] = std::isnan(d) ? 1 : 0;
    if (unknown[i]) {
      set_mask_bit(raw.data(), i);
      continue;
    }
    codes[i] = code_of_delta(header, d);
  }
  residual_plane<std::uint16_t>(codes.data(), unknown.data(), w, h, header.predictor,
                                residual.data());
  std::uint8_t* low = raw.data() + mask_bytes(n);
  std::uint8_t* high = low + n;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint16_t z = zigzag(residual[i]);
    low[i] = static_cast<std::uint8_t>(z & 0xFF);
    high[i] = static_cast<std::uint8_t>(z >> 8);
  }
  return zstd_compress(raw, level);
}

ParseStatus decode_delta(std::span<const std::uint8_t> data, const DeltaPlaneHeader& header,
                         DeltaMap& delta, std::uint64_t& unknown_samples) {
  const std::size_t w = static_cast<std::size_t>(delta.width());
  const std::size_t h = static_cast<std::size_t>(delta.height());
  const std::size_t n = w * h;  // the caller checked w, h against the limits
  std::vector<std::uint8_t> raw(mask_bytes(n) + 2 * n);
  if (auto e = zstd_decompress_exact(data, raw)) return e;
  if (!mask_padding_clear(raw.data(), n))
    return ParseError{StreamErrorId::kPlaneDecodeFailed, "δ mask padding bits not 0"};
  std::vector<std::uint16_t> codes(n);
  const std::uint8_t* low = raw.data() + mask_bytes(n);
  const std::uint8_t* high = low + n;
  for (std::size_t i = 0; i < n; ++i)
    codes[i] = unzigzag(static_cast<std::uint16_t>(low[i] | (high[i] << 8)));
  reconstruct_plane<std::uint16_t>(codes.data(), w, h, header.predictor);
  // On large planes, δ of every code once (65536 evaluations) is cheaper than one per sample.
  std::vector<float> table;
  if (n > 65536) {
    table.resize(65536);
    for (std::size_t c = 0; c < table.size(); ++c)
      table[c] = delta_of_code(header, static_cast<std::uint16_t>(c));
  }
  unknown_samples = 0;
  float* out = delta.data();
  for (std::size_t i = 0; i < n; ++i) {
    const bool unknown = mask_bit(raw.data(), i);
    unknown_samples += unknown;
    out[i] = unknown ? kUnknownDelta
                     : (table.empty() ? delta_of_code(header, codes[i]) : table[codes[i]]);
  }
  return std::nullopt;
}

}  // namespace stereocast::bitstream_internal
