#include "stereocast/plane_digest.h"

#include <bit>
#include <cmath>
#include <cstdio>

#include "chunk.h"

namespace stereocast {

std::vector<std::uint8_t> texture_plane_bytes(const Image& texture) {
  return {texture.data(), texture.data() + texture.size()};
}

std::vector<std::uint8_t> delta_plane_bytes(const DeltaMap& delta) {
  std::vector<std::uint8_t> out(delta.size() * 4);
  for (std::size_t i = 0; i < delta.size(); ++i) {
    const float d = delta.data()[i];
    const std::uint32_t bits = std::isnan(d) ? 0x7FC00000u : std::bit_cast<std::uint32_t>(d);
    for (int b = 0; b < 4; ++b) out[4 * i + b] = static_cast<std::uint8_t>(bits >> (8 * b));
  }
  return out;
}

std::vector<std::uint8_t> texture_conformance_bytes(const ReferenceView& view,
                                                    const ViewCodingInfo& info) {
  if (info.texture_coding == TextureCoding::kVideo) return info.texture_picture;
  return texture_plane_bytes(view.texture);
}

std::uint32_t crc32_bytes(std::span<const std::uint8_t> bytes) {
  return bitstream_internal::crc32_of(bytes);
}

std::string texture_coding_name(TextureCoding coding) {
  switch (coding) {
    case TextureCoding::kLossless:
      return "lossless";
    case TextureCoding::kJpeg:
      return "jpeg";
    case TextureCoding::kVideo:
      return "video";
  }
  return "?";
}

std::string predictor_name(Predictor predictor) {
  switch (predictor) {
    case Predictor::kNone:
      return "none";
    case Predictor::kLeft:
      return "left";
    case Predictor::kMed:
      return "med";
  }
  return "?";
}

std::string unit_log_lines(const AccessUnit& unit, const UnitInfo& info) {
  std::string out;
  for (std::size_t v = 0; v < unit.views.size(); ++v) {
    const ReferenceView& rv = unit.views[v];
    char crcs[64];
    std::snprintf(crcs, sizeof crcs, "%08x delta %08x",
                  crc32_bytes(texture_conformance_bytes(rv, info.views.at(v))),
                  crc32_bytes(delta_plane_bytes(rv.delta)));
    out += "unit " + std::to_string(unit.index) + " ts " + std::to_string(unit.timestamp) +
           " view " + std::to_string(v) + " " + rv.name + " " + std::to_string(rv.view.width()) +
           "x" + std::to_string(rv.view.height()) + " texture " +
           texture_coding_name(info.views.at(v).texture_coding) + " " + crcs + "\n";
    if (rv.occlusion) {
      char crc[16];
      std::snprintf(crc, sizeof crc, "%08x", crc32_bytes(occlusion_layer_bytes(*rv.occlusion)));
      out += "occl " + std::to_string(v) + " " +
             std::to_string(info.views.at(v).occlusion_samples) + " " + crc + "\n";
    }
  }
  return out;
}

std::vector<std::uint8_t> occlusion_layer_bytes(const OcclusionLayer& layer) {
  std::vector<std::uint8_t> out = texture_plane_bytes(layer.colour);
  const std::vector<std::uint8_t> delta = delta_plane_bytes(layer.delta);
  out.insert(out.end(), delta.begin(), delta.end());
  return out;
}

std::string error_log_line(const StreamError& error) {
  return "error " + std::string(stream_error_name(error.id)) + " at " +
         std::to_string(error.offset) + "\n";
}

}  // namespace stereocast
