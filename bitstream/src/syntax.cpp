#include "syntax.h"

#include <cmath>

#include "byte_io.h"
#include "stereocast/rig_file.h"

namespace stereocast::bitstream_internal {
namespace {

ParseError bad_length(const char* table, std::size_t got, const std::string& expected) {
  return {StreamErrorId::kBadChunkLength, std::string(table) + " payload is " +
                                              std::to_string(got) + " bytes, expected " + expected};
}
ParseError invalid(const std::string& message) { return {StreamErrorId::kInvalidField, message}; }

std::array<double, 3> read_vec3(ByteReader& r) { return {r.f64(), r.f64(), r.f64()}; }
void write_vec3(ByteWriter& w, const std::array<double, 3>& v) {
  for (double x : v) w.f64(x);
}
bool valid_predictor(std::uint8_t p) { return p <= static_cast<std::uint8_t>(Predictor::kMed); }

}  // namespace

ParseStatus read_stream_header(std::span<const std::uint8_t> payload, StreamHeader& out) {
  ByteReader r(payload);
  // The version comes first and is judged before the size: another major may change all else.
  out.version_major = r.u8();
  out.version_minor = r.u8();
  if (r.failed()) return bad_length("SHDR", payload.size(), "at least 2");
  if (out.version_major != kBitstreamVersionMajor)
    return ParseError{StreamErrorId::kUnsupportedVersion,
                      "stream version " + std::to_string(out.version_major) + "." +
                          std::to_string(out.version_minor) + ", this decoder reads " +
                          std::to_string(kBitstreamVersionMajor) + ".x"};
  // A higher minor version may append fields: a 1.0 reader reads its 24 bytes and ignores
  // the rest, and the reserved fields, which a later minor may define.
  const bool exact = out.version_minor <= kBitstreamVersionMinor;
  if (exact ? payload.size() != kStreamHeaderSize : payload.size() < kStreamHeaderSize)
    return bad_length("SHDR", payload.size(), exact ? "24" : "at least 24");
  out.profile = r.u8();
  const std::uint8_t reserved0 = r.u8();
  out.time_base.numerator = r.u32();
  out.time_base.denominator = r.u32();
  const std::uint32_t max_width = r.u32(), max_height = r.u32();
  const std::uint16_t max_views = r.u16(), reserved1 = r.u16();
  if (out.profile != kProfileMain && out.profile != kProfileVideo)
    return ParseError{StreamErrorId::kUnsupportedProfile,
                      "profile " + std::to_string(out.profile) + " (version 1 defines 0 and 1)"};
  if (exact && (reserved0 != 0 || reserved1 != 0)) return invalid("SHDR reserved field not 0");
  if (out.time_base.numerator == 0 || out.time_base.denominator == 0)
    return invalid("SHDR time base has a zero term");
  if (max_width == 0 || max_height == 0 || max_width > 0x7FFFFFFFu || max_height > 0x7FFFFFFFu)
    return invalid("SHDR maximum size " + std::to_string(max_width) + "x" +
                   std::to_string(max_height) + " outside 1..2^31-1");
  if (max_views == 0) return invalid("SHDR maximum view count is 0");
  out.max_width = static_cast<int>(max_width);
  out.max_height = static_cast<int>(max_height);
  out.max_views = max_views;
  return std::nullopt;
}

std::vector<std::uint8_t> write_stream_header(const StreamHeader& h) {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  w.u8(static_cast<std::uint8_t>(h.version_major));
  w.u8(static_cast<std::uint8_t>(h.version_minor));
  w.u8(static_cast<std::uint8_t>(h.profile));
  w.u8(0);
  w.u32(h.time_base.numerator);
  w.u32(h.time_base.denominator);
  w.u32(static_cast<std::uint32_t>(h.max_width));
  w.u32(static_cast<std::uint32_t>(h.max_height));
  w.u16(static_cast<std::uint16_t>(h.max_views));
  w.u16(0);
  return out;
}

ParseStatus read_unit_header(std::span<const std::uint8_t> payload, UnitHeader& out) {
  if (payload.size() != kUnitHeaderSize) return bad_length("AUHD", payload.size(), "28");
  ByteReader r(payload);
  out.index = r.u64();
  out.timestamp = r.i64();
  out.view_count = r.u16();
  const std::uint8_t flags = r.u8(), reserved = r.u8();
  out.body_bytes = r.u64();
  if (out.view_count == 0) return invalid("AUHD view count is 0");
  // Bit 1 (random access) is the video profile's; the caller judges it against the profile.
  if ((flags & ~3u) != 0 || reserved != 0) return invalid("AUHD reserved bits not 0");
  out.has_placement = (flags & 1u) != 0;
  out.random_access = (flags & 2u) != 0;
  return std::nullopt;
}

std::vector<std::uint8_t> write_unit_header(const UnitHeader& h) {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  w.u64(h.index);
  w.i64(h.timestamp);
  w.u16(h.view_count);
  w.u8(static_cast<std::uint8_t>((h.has_placement ? 1 : 0) | (h.random_access ? 2 : 0)));
  w.u8(0);
  w.u64(h.body_bytes);
  return out;
}

ParseStatus read_placement(std::span<const std::uint8_t> payload, Placement& out) {
  if (payload.size() != kPlacementSize) return bad_length("PLAC", payload.size(), "104");
  ByteReader r(payload);
  const double scale = r.f64();
  Mat3 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = r.f64();
  const auto t = read_vec3(r);
  Result<Placement> p = Placement::create(scale, R, Vec3{t[0], t[1], t[2]});
  if (!p.ok()) return ParseError{StreamErrorId::kInvalidPlacement, p.status().message()};
  out = *p;
  return std::nullopt;
}

std::vector<std::uint8_t> write_placement(const Placement& p) {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  w.f64(p.scale);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) w.f64(p.R(i, j));
  write_vec3(w, {p.t.x, p.t.y, p.t.z});
  return out;
}

ParseStatus read_view_header(std::span<const std::uint8_t> payload, ViewHeader& out) {
  ByteReader r(payload);
  out.view_index = r.u16();
  out.width = r.u32();
  out.height = r.u32();
  out.C = read_vec3(r);
  out.U = read_vec3(r);
  out.V = read_vec3(r);
  out.O = read_vec3(r);
  const std::uint8_t name_length = r.u8();
  if (r.failed() || payload.size() != 107u + name_length)
    return bad_length("VIEW", payload.size(), "107 + name length");
  const auto name = r.bytes(name_length);
  out.name.assign(name.begin(), name.end());
  if (!is_valid_camera_name(out.name)) return invalid("VIEW name is not a valid camera name");
  if (out.width == 0 || out.height == 0 || out.width > 0x7FFFFFFFu || out.height > 0x7FFFFFFFu)
    return invalid("VIEW size " + std::to_string(out.width) + "x" + std::to_string(out.height) +
                   " outside 1..2^31-1");
  return std::nullopt;
}

ViewHeader view_header_of(const ReferenceView& rv, std::size_t index) {
  ViewHeader h;
  h.view_index = static_cast<std::uint16_t>(index);
  h.width = static_cast<std::uint32_t>(rv.view.width());
  h.height = static_cast<std::uint32_t>(rv.view.height());
  const auto arr = [](const Vec3& v) { return std::array<double, 3>{v.x, v.y, v.z}; };
  h.C = arr(rv.view.C());
  h.U = arr(rv.view.U());
  h.V = arr(rv.view.V());
  h.O = arr(rv.view.O());
  h.name = rv.name;
  return h;
}

std::vector<std::uint8_t> write_view_header(const ViewHeader& h) {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  w.u16(h.view_index);
  w.u32(h.width);
  w.u32(h.height);
  write_vec3(w, h.C);
  write_vec3(w, h.U);
  write_vec3(w, h.V);
  write_vec3(w, h.O);
  w.u8(static_cast<std::uint8_t>(h.name.size()));
  w.bytes({reinterpret_cast<const std::uint8_t*>(h.name.data()), h.name.size()});
  return out;
}

ParseStatus read_texture_plane(std::span<const std::uint8_t> payload, TexturePlaneHeader& out,
                               std::span<const std::uint8_t>& data) {
  if (payload.size() < 5) return bad_length("TXTR", payload.size(), "at least 5");
  ByteReader r(payload);
  const std::uint8_t coding = r.u8(), predictor = r.u8(), transform = r.u8(), reserved = r.u8();
  data = r.rest();
  if (coding > 2) return invalid("TXTR coding " + std::to_string(coding) + " (0, 1 or 2)");
  if (reserved != 0) return invalid("TXTR reserved field not 0");
  out.coding = static_cast<TextureCoding>(coding);
  if (out.coding != TextureCoding::kLossless && (predictor != 0 || transform != 0))
    return invalid("TXTR JPEG or video plane with a predictor or colour transform");
  if (!valid_predictor(predictor)) return invalid("TXTR predictor " + std::to_string(predictor));
  if (transform > 1) return invalid("TXTR colour transform " + std::to_string(transform));
  out.predictor = static_cast<Predictor>(predictor);
  out.subtract_green = transform == 1;
  return std::nullopt;
}

std::vector<std::uint8_t> write_texture_plane(const TexturePlaneHeader& h,
                                              std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> out;
  out.reserve(4 + data.size());
  ByteWriter w(out);
  w.u8(static_cast<std::uint8_t>(h.coding));
  w.u8(static_cast<std::uint8_t>(h.predictor));
  w.u8(h.subtract_green ? 1 : 0);
  w.u8(0);
  w.bytes(data);
  return out;
}

ParseStatus read_delta_plane(std::span<const std::uint8_t> payload, DeltaPlaneHeader& out,
                             std::span<const std::uint8_t>& data) {
  if (payload.size() < 21) return bad_length("DLTA", payload.size(), "at least 21");
  ByteReader r(payload);
  const std::uint8_t coding = r.u8(), predictor = r.u8();
  const std::uint16_t reserved = r.u16();
  out.offset = r.f64();
  out.step = r.f64();
  if (coding > 1) return invalid("DLTA coding " + std::to_string(coding) + " (0 or 1)");
  out.coding = static_cast<DeltaCoding>(coding);
  if (out.coding == DeltaCoding::kVideo) {
    const std::uint32_t mask_size = r.u32();
    out.mask = r.bytes(mask_size);
    if (r.failed() || r.remaining() == 0)
      return bad_length("DLTA", payload.size(), "24 + mask size + at least 1");
  }
  data = r.rest();
  if (reserved != 0) return invalid("DLTA reserved field not 0");
  if (!valid_predictor(predictor) || (out.coding == DeltaCoding::kVideo && predictor != 0))
    return invalid("DLTA predictor " + std::to_string(predictor));
  out.predictor = static_cast<Predictor>(predictor);
  // Every code must map to a finite δ >= 0: offset >= 0, step > 0, the largest code finite.
  const double max_code = out.coding == DeltaCoding::kVideo ? kVideoDeltaMaxCode : 65535.0;
  if (!(std::isfinite(out.offset) && out.offset >= 0 && std::isfinite(out.step) && out.step > 0 &&
        std::isfinite(out.offset + max_code * out.step)))
    return ParseError{out.coding == DeltaCoding::kVideo ? StreamErrorId::kInvalidDeltaMapping
                                                        : StreamErrorId::kInvalidField,
                      "DLTA quantisation offset/step not finite, offset < 0 or step <= 0"};
  return std::nullopt;
}

std::vector<std::uint8_t> write_delta_plane(const DeltaPlaneHeader& h,
                                            std::span<const std::uint8_t> data,
                                            std::span<const std::uint8_t> mask) {
  std::vector<std::uint8_t> out;
  out.reserve(24 + mask.size() + data.size());
  ByteWriter w(out);
  w.u8(static_cast<std::uint8_t>(h.coding));
  w.u8(static_cast<std::uint8_t>(h.predictor));
  w.u16(0);
  w.f64(h.offset);
  w.f64(h.step);
  if (h.coding == DeltaCoding::kVideo) {
    w.u32(static_cast<std::uint32_t>(mask.size()));
    w.bytes(mask);
  }
  w.bytes(data);
  return out;
}

ParseStatus read_correspondences(std::span<const std::uint8_t> payload,
                                 std::vector<SparseCorrespondence>& out) {
  ByteReader r(payload);
  const std::uint32_t count = r.u32();
  // Compare in 64 bits: 18·count cannot overflow there.
  if (r.failed() || payload.size() != 4 + 18 * std::uint64_t{count})
    return bad_length("corr", payload.size(), "4 + 18 x count");
  out.clear();
  out.reserve(count);  // bounded by the payload size just checked
  for (std::uint32_t i = 0; i < count; ++i) {
    SparseCorrespondence c;
    c.x = r.f32();
    c.y = r.f32();
    c.other_view = r.u16();
    c.other_x = r.f32();
    c.other_y = r.f32();
    if (!(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.other_x) &&
          std::isfinite(c.other_y)))
      return invalid("corr entry " + std::to_string(i) + " has a non-finite coordinate");
    out.push_back(c);
  }
  return std::nullopt;
}

std::vector<std::uint8_t> write_correspondences(const std::vector<SparseCorrespondence>& list) {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  w.u32(static_cast<std::uint32_t>(list.size()));
  for (const auto& c : list) {
    w.f32(c.x);
    w.f32(c.y);
    w.u16(c.other_view);
    w.f32(c.other_x);
    w.f32(c.other_y);
  }
  return out;
}

ParseStatus read_occlusion_layer(std::span<const std::uint8_t> payload, OcclusionLayerHeader& out,
                                 std::span<const std::uint8_t>& data) {
  if (payload.size() <= kOcclusionLayerHeaderSize)
    return bad_length("occl", payload.size(), "at least 29");
  ByteReader r(payload);
  out.coding = r.u8();
  const std::uint8_t reserved[3] = {r.u8(), r.u8(), r.u8()};
  out.width = r.u32();
  out.height = r.u32();
  out.offset = r.f64();
  out.step = r.f64();
  data = r.rest();
  if (out.coding != 0) return invalid("occl coding " + std::to_string(out.coding) + " (0)");
  if (reserved[0] || reserved[1] || reserved[2]) return invalid("occl reserved bytes not 0");
  if (!(std::isfinite(out.offset) && out.offset >= 0 && std::isfinite(out.step) && out.step > 0 &&
        std::isfinite(out.offset + 65535.0 * out.step)))
    return invalid("occl δ offset/step not finite, offset < 0 or step <= 0");
  return std::nullopt;
}

std::vector<std::uint8_t> write_occlusion_layer(const OcclusionLayerHeader& h,
                                                std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  w.u8(h.coding);
  w.u8(0);
  w.u16(0);
  w.u32(h.width);
  w.u32(h.height);
  w.f64(h.offset);
  w.f64(h.step);
  w.bytes(data);
  return out;
}

ParseStatus read_viewing_zone(std::span<const std::uint8_t> payload, ViewingZone& out) {
  if (payload.size() != kViewingZoneSize) return bad_length("zone", payload.size(), "48");
  ByteReader r(payload);
  const auto lo = read_vec3(r), hi = read_vec3(r);
  for (int i = 0; i < 3; ++i)
    if (!(std::isfinite(lo[i]) && std::isfinite(hi[i]) && lo[i] <= hi[i]))
      return invalid("zone corners not finite with min <= max");
  out.min = {lo[0], lo[1], lo[2]};
  out.max = {hi[0], hi[1], hi[2]};
  return std::nullopt;
}

std::vector<std::uint8_t> write_viewing_zone(const ViewingZone& z) {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  write_vec3(w, {z.min.x, z.min.y, z.min.z});
  write_vec3(w, {z.max.x, z.max.y, z.max.z});
  return out;
}

}  // namespace stereocast::bitstream_internal
