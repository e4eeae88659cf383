// Conformance digests (spec §9): the byte layout in which decoded planes are hashed, their
// CRC-32 and MD5, and the normative --log line format, shared by stereocast-inspect, the
// conformance generator and any decoder that wants to compare its output with the suite's.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "stereocast/bitstream.h"

namespace stereocast {

// Texture: R, G, B bytes per pixel, pixels row-major, top row first (spec §9.1).
std::vector<std::uint8_t> texture_plane_bytes(const Image& texture);
// δ: IEEE 754 binary32 little-endian per sample, row-major; every unknown sample (any NaN)
// as the canonical quiet NaN 0x7FC00000 (spec §9.1).
std::vector<std::uint8_t> delta_plane_bytes(const DeltaMap& delta);

// What conformance hashes of a view's texture (spec §9.1): the RGB bytes above, or for the
// video profile the picture as the HEVC decoder output it (ViewCodingInfo::texture_picture,
// which the reader keeps only when asked: StreamReader::keep_pictures, read_stream's flag).
std::vector<std::uint8_t> texture_conformance_bytes(const ReferenceView& view,
                                                    const ViewCodingInfo& info);

// An occlusion layer (spec §9.1): its colour as texture_plane_bytes (0 where it has no
// sample), then its δ as delta_plane_bytes.
std::vector<std::uint8_t> occlusion_layer_bytes(const OcclusionLayer& layer);

// CRC-32/ISO-HDLC (the zlib and PNG CRC).
std::uint32_t crc32_bytes(std::span<const std::uint8_t> bytes);
// MD5 (RFC 1321) as 32 lower-case hex digits.
std::string md5_hex(std::span<const std::uint8_t> bytes);

// The --log lines of one decoded unit, one per view (and one more after it for a view with an
// occlusion layer), each ending in '\n' (spec §9.2):
//   unit <index> ts <timestamp> view <v> <name> <w>x<h> texture <coding> <crc> delta <crc>
// (the texture CRC over texture_conformance_bytes).
std::string unit_log_lines(const AccessUnit& unit, const UnitInfo& info);
// The --log line of a stream error: "error <id> at <offset>\n".
std::string error_log_line(const StreamError& error);

std::string texture_coding_name(TextureCoding coding);  // "lossless" | "jpeg" | "video"
std::string predictor_name(Predictor predictor);        // "none" | "left" | "med"

}  // namespace stereocast
