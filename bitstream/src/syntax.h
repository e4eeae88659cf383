// The syntax tables of spec/bitstream.md §4-8: one struct per chunk payload, one function
// that reads it and one that writes it, named after the table. Readers check every field
// the spec constrains on its own; checks that need context (limits, view counts) are the
// caller's.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "stereocast/bitstream.h"

namespace stereocast::bitstream_internal {

// A violation found while parsing: a stable id (StreamErrorId::k...) and a message.
struct ParseError {
  StreamErrorId id;
  std::string message;
};
using ParseStatus = std::optional<ParseError>;

// §4 stream_header (SHDR), 24 bytes in version 1.0.
inline constexpr std::size_t kStreamHeaderSize = 24;
ParseStatus read_stream_header(std::span<const std::uint8_t> payload, StreamHeader& out);
std::vector<std::uint8_t> write_stream_header(const StreamHeader& header);

// §5.1 unit_header (AUHD).
struct UnitHeader {
  std::uint64_t index = 0;
  std::int64_t timestamp = 0;
  std::uint16_t view_count = 0;
  bool has_placement = false;
  bool random_access = false;    // flag bit 1, the video profile's random-access unit (§13.1)
  std::uint64_t body_bytes = 0;  // bytes of the unit after the AUHD chunk
};
inline constexpr std::size_t kUnitHeaderSize = 28;
ParseStatus read_unit_header(std::span<const std::uint8_t> payload, UnitHeader& out);
std::vector<std::uint8_t> write_unit_header(const UnitHeader& header);

// §5.2 placement (PLAC).
inline constexpr std::size_t kPlacementSize = 104;
ParseStatus read_placement(std::span<const std::uint8_t> payload, Placement& out);
std::vector<std::uint8_t> write_placement(const Placement& placement);

// §5.3 view_header (VIEW). The camera is checked to be a valid view (finite, det P > 0).
struct ViewHeader {
  std::uint16_t view_index = 0;
  std::uint32_t width = 0, height = 0;
  std::array<double, 3> C{}, U{}, V{}, O{};
  std::string name;
};
ParseStatus read_view_header(std::span<const std::uint8_t> payload, ViewHeader& out);
std::vector<std::uint8_t> write_view_header(const ViewHeader& header);
// The VIEW of a reference view, `index` in its unit (both profiles' writers).
ViewHeader view_header_of(const ReferenceView& view, std::size_t index);

// §6.1 texture_plane (TXTR): a 4-byte plane header, then the coded data.
struct TexturePlaneHeader {
  TextureCoding coding = TextureCoding::kLossless;
  Predictor predictor = Predictor::kNone;
  bool subtract_green = false;
};
ParseStatus read_texture_plane(std::span<const std::uint8_t> payload, TexturePlaneHeader& out,
                               std::span<const std::uint8_t>& data);
std::vector<std::uint8_t> write_texture_plane(const TexturePlaneHeader& header,
                                              std::span<const std::uint8_t> data);

// §7.1 delta_plane (DLTA): a 20-byte plane header (quantisation), then the coded data. In the
// video profile (§13.3, coding 1) a 4-byte mask size and the unknown mask come between them.
enum class DeltaCoding : std::uint8_t { kQuantised = 0, kVideo = 1 };
inline constexpr int kVideoDeltaMaxCode = 1023;  // 10-bit codes
struct DeltaPlaneHeader {
  DeltaCoding coding = DeltaCoding::kQuantised;
  Predictor predictor = Predictor::kNone;
  double offset = 0, step = 1;
  std::span<const std::uint8_t> mask;  // video coding: the mask's zstd frame
};
ParseStatus read_delta_plane(std::span<const std::uint8_t> payload, DeltaPlaneHeader& out,
                             std::span<const std::uint8_t>& data);
// `mask` is written only for the video coding (its size field, then the bytes).
std::vector<std::uint8_t> write_delta_plane(const DeltaPlaneHeader& header,
                                            std::span<const std::uint8_t> data,
                                            std::span<const std::uint8_t> mask = {});

// §8.1 viewing zone (zone, ancillary): min then max corner, f64 each. Checked for finite
// corners with min <= max; containing the reference centres is the caller's check.
inline constexpr std::size_t kViewingZoneSize = 48;
ParseStatus read_viewing_zone(std::span<const std::uint8_t> payload, ViewingZone& out);
std::vector<std::uint8_t> write_viewing_zone(const ViewingZone& zone);

// §8.2 occlusion layer (occl, ancillary): the layer's size (which must be its view's: the
// caller's check), its δ mapping, then one zstd frame.
struct OcclusionLayerHeader {
  std::uint8_t coding = 0;  // 0: zstd (the only one defined)
  std::uint32_t width = 0, height = 0;
  double offset = 0, step = 1;  // δ = offset + step·code, as a DLTA's (§7.2)
};
inline constexpr std::size_t kOcclusionLayerHeaderSize = 28;
ParseStatus read_occlusion_layer(std::span<const std::uint8_t> payload, OcclusionLayerHeader& out,
                                 std::span<const std::uint8_t>& data);
std::vector<std::uint8_t> write_occlusion_layer(const OcclusionLayerHeader& header,
                                                std::span<const std::uint8_t> data);

// §8 correspondences (corr, ancillary): 18 bytes per entry. other_view is checked by the
// caller against the unit's view count.
ParseStatus read_correspondences(std::span<const std::uint8_t> payload,
                                 std::vector<SparseCorrespondence>& out);
std::vector<std::uint8_t> write_correspondences(const std::vector<SparseCorrespondence>& list);

}  // namespace stereocast::bitstream_internal
