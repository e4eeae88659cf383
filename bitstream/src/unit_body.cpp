// A flat parser following spec §5-8: chunk by chunk, every length checked against the bytes
// present and the unit's declared end before it is used; planes are allocated only after the
// whole unit's structure (every CRC, every size against the limits) is valid.
#include "unit_body.h"

#include <future>

#include "plane_coding.h"
#include "video_planes.h"

namespace stereocast::bitstream_internal {
namespace {

std::uint32_t get_u32(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) << 24 | static_cast<std::uint32_t>(b[at + 1]) << 16 |
         static_cast<std::uint32_t>(b[at + 2]) << 8 | b[at + 3];
}

StreamError error_at(std::size_t offset, StreamErrorId id, std::string message) {
  return {id, offset, std::move(message)};
}
StreamError error_at(std::size_t offset, const ParseError& e) { return {e.id, offset, e.message}; }

// width, height < 2^31 (VIEW syntax), so the product fits in 64 bits.
std::uint64_t samples(const ViewHeader& h) { return std::uint64_t{h.width} * h.height; }

}  // namespace

Take take_chunk(std::span<const std::uint8_t> bytes, std::size_t pos, std::size_t end,
                bool end_is_hard, const ReadLimits& limits, RawChunk& out, ParseError& err) {
  if (end - pos < 8) {
    if (!end_is_hard) return Take::kNeedMore;
    err = {StreamErrorId::kChunkOverrunsUnit, "chunk header crosses the end of the access unit"};
    return Take::kError;
  }
  const std::uint32_t length = get_u32(bytes, pos);
  std::copy(bytes.begin() + static_cast<std::ptrdiff_t>(pos + 4),
            bytes.begin() + static_cast<std::ptrdiff_t>(pos + 8), out.type.begin());
  // The limit is judged on the length field alone, before waiting for the payload.
  if (length > limits.max_chunk_bytes) {
    err = {StreamErrorId::kLimitExceeded,
           "chunk " + type_name(out.type) + " of " + std::to_string(length) +
               " bytes exceeds the decoder's limit of " + std::to_string(limits.max_chunk_bytes)};
    return Take::kError;
  }
  // pos <= end, so end - pos does not wrap; compare without forming pos + length.
  if (end - pos < kChunkOverhead || end - pos - kChunkOverhead < length) {
    if (!end_is_hard) return Take::kNeedMore;
    err = {StreamErrorId::kChunkOverrunsUnit, "chunk " + type_name(out.type) + " of " +
                                                  std::to_string(length) +
                                                  " bytes runs past the end of its access unit"};
    return Take::kError;
  }
  out.offset = pos;
  out.payload = bytes.subspan(pos + 8, length);
  out.stored_crc = get_u32(bytes, pos + 8 + length);
  if (!out.crc_ok()) {
    err = {StreamErrorId::kChunkCrcMismatch, "chunk " + type_name(out.type) + " fails its CRC"};
    return Take::kError;
  }
  return Take::kOk;
}

bool is_known(const ChunkType& t) {
  using namespace chunk_type;
  for (const ChunkType& k :
       {kSync, kStreamHeader, kUnitHeader, kPlacement, kView, kTexture, kDelta, kCorrespondences})
    if (t == k) return true;
  return false;
}

ChunkInfo info_of(const RawChunk& c) {
  return {c.offset, type_name(c.type), static_cast<std::uint32_t>(c.payload.size())};
}

// The chunks of one view, in stream order.
struct UnitBody::ViewChunks {
  ViewHeader header;
  std::optional<View> view;
  std::size_t texture_offset = 0, delta_offset = 0;
  TexturePlaneHeader texture;
  std::span<const std::uint8_t> texture_data;
  DeltaPlaneHeader delta;
  std::span<const std::uint8_t> delta_data;
  std::vector<SparseCorrespondence> correspondences;
  bool has_correspondences = false;
  bool has_occlusion = false;  // an occl came after the DLTA (the view's, valid or not)
  std::size_t occlusion_offset = 0;
  OcclusionLayerHeader occlusion;
  std::span<const std::uint8_t> occlusion_data;  // empty: no usable layer
};

UnitBody::UnitBody(const UnitHeader& unit, const StreamHeader& header, const ReadLimits& limits,
                   VideoState* video, std::uint64_t segment_at, PlanePool* pool)
    : unit_(unit),
      header_(header),
      limits_(limits),
      video_(video),
      segment_at_(segment_at),
      pool_(pool),
      expect_(unit.has_placement ? Expect::kPlacement : Expect::kView) {}
UnitBody::~UnitBody() = default;

std::string UnitBody::ignored(const char* type, std::size_t offset, const std::string& why) const {
  return std::string(type) + " at byte " + std::to_string(segment_at_ + offset) +
         " ignored: " + why;
}

std::optional<StreamError> UnitBody::accept(const RawChunk& c, UnitInfo& info) {
  using namespace chunk_type;
  if (!is_critical(c.type)) {
    if (c.type == kCorrespondences) accept_correspondences(c, info);
    if (c.type == kViewingZone) accept_viewing_zone(c, info);
    if (c.type == kOcclusionLayer) accept_occlusion_layer(c, info);
    return std::nullopt;  // other ancillary chunks: skipped (spec §3.2)
  }
  if (!is_known(c.type))
    return error_at(c.offset, StreamErrorId::kUnknownCriticalChunk,
                    "unknown critical chunk " + type_name(c.type));
  const auto unexpected = [&] {
    return error_at(c.offset, StreamErrorId::kUnexpectedChunk,
                    "chunk " + type_name(c.type) + " out of order in the access unit");
  };
  if (c.type == kPlacement) {
    if (expect_ != Expect::kPlacement) return unexpected();
    Placement p;
    if (auto e = read_placement(c.payload, p)) return error_at(c.offset, *e);
    placement_ = p;
    expect_ = Expect::kView;
  } else if (c.type == kView) {
    if (!(expect_ == Expect::kView ||
          (expect_ == Expect::kAfterDelta && views_.size() < unit_.view_count)))
      return unexpected();
    return accept_view(c);
  } else if (c.type == kTexture) {
    if (expect_ != Expect::kTexture) return unexpected();
    return accept_texture(c);
  } else if (c.type == kDelta) {
    if (expect_ != Expect::kDelta) return unexpected();
    return accept_delta(c);
  } else {
    return unexpected();  // SYNC, SHDR or AUHD inside a unit body
  }
  return std::nullopt;
}

std::optional<StreamError> UnitBody::accept_view(const RawChunk& c) {
  ViewChunks v;
  if (auto e = read_view_header(c.payload, v.header)) return error_at(c.offset, *e);
  const ViewHeader& h = v.header;
  const std::string who = "view " + std::to_string(h.view_index);
  const std::string size = std::to_string(h.width) + "x" + std::to_string(h.height);
  if (h.view_index != views_.size())
    return error_at(c.offset, StreamErrorId::kInvalidField,
                    "VIEW index " + std::to_string(h.view_index) + " where " +
                        std::to_string(views_.size()) + " is due");
  // Sizes, before anything is allocated: the stream's promise, the decoder's limits, the
  // decoded-size budget of the whole unit (spec §11).
  if (h.width > static_cast<std::uint32_t>(header_.max_width) ||
      h.height > static_cast<std::uint32_t>(header_.max_height))
    return error_at(c.offset, StreamErrorId::kExceedsStreamLimits,
                    who + " is " + size + ", beyond the stream header's maximum " +
                        std::to_string(header_.max_width) + "x" +
                        std::to_string(header_.max_height));
  if (h.width > static_cast<std::uint32_t>(limits_.max_width) ||
      h.height > static_cast<std::uint32_t>(limits_.max_height))
    return error_at(c.offset, StreamErrorId::kLimitExceeded,
                    who + " is " + size + ", beyond the decoder's limit");
  samples_ += samples(h);  // at most 16 bits of views times 62 bits: no overflow
  if (samples_ > limits_.max_unit_samples)
    return error_at(c.offset, StreamErrorId::kDecodedSizeExceeded,
                    "views 0.." + std::to_string(h.view_index) + " hold " +
                        std::to_string(samples_) + " samples, beyond the budget of " +
                        std::to_string(limits_.max_unit_samples) + " per unit");
  Result<View> view = View::from_uvo({h.C[0], h.C[1], h.C[2]}, {h.U[0], h.U[1], h.U[2]},
                                     {h.V[0], h.V[1], h.V[2]}, {h.O[0], h.O[1], h.O[2]},
                                     static_cast<int>(h.width), static_cast<int>(h.height));
  if (!view.ok())
    return error_at(c.offset, StreamErrorId::kInvalidCamera, who + ": " + view.status().message());
  v.view = *view;
  // A period keeps its views' sizes (spec §13.1).
  if (const VideoPeriodView* p = period_view(views_.size());
      p && (p->width != h.width || p->height != h.height))
    return error_at(c.offset, StreamErrorId::kInvalidField,
                    who + " is " + size + ", its random-access unit's was " +
                        std::to_string(p->width) + "x" + std::to_string(p->height));
  views_.push_back(std::move(v));
  expect_ = Expect::kTexture;
  return std::nullopt;
}

const VideoPeriodView* UnitBody::period_view(std::size_t index) const {
  if (!video_ || unit_.random_access || index >= video_->period.size()) return nullptr;
  return &video_->period[index];
}

std::optional<StreamError> UnitBody::accept_texture(const RawChunk& c) {
  ViewChunks& v = views_.back();
  if (auto e = read_texture_plane(c.payload, v.texture, v.texture_data))
    return error_at(c.offset, *e);
  // Each profile codes its textures one way: the video profile with HEVC only (spec §13.2).
  if ((v.texture.coding == TextureCoding::kVideo) != (video_ != nullptr))
    return error_at(c.offset, StreamErrorId::kInvalidField,
                    video_ ? "TXTR coding other than video in the video profile"
                           : "TXTR video coding outside the video profile");
  // The plane data's own structure, judged without decoding (spec §6.1, §6.3, §13.2).
  const ParseStatus e = v.texture.coding == TextureCoding::kVideo
                            ? check_hevc_structure(v.texture_data, unit_.random_access)
                        : v.texture.coding == TextureCoding::kLossless
                            ? check_zstd_frame(v.texture_data, texture_raw_bytes(samples(v.header)))
                            : check_jpeg_structure(v.texture_data, v.header.width, v.header.height);
  if (e) return error_at(c.offset, *e);
  v.texture_offset = c.offset;
  expect_ = Expect::kDelta;
  return std::nullopt;
}

std::optional<StreamError> UnitBody::accept_delta(const RawChunk& c) {
  ViewChunks& v = views_.back();
  if (auto e = read_delta_plane(c.payload, v.delta, v.delta_data)) return error_at(c.offset, *e);
  if ((v.delta.coding == DeltaCoding::kVideo) != (video_ != nullptr))
    return error_at(c.offset, StreamErrorId::kInvalidField,
                    video_ ? "DLTA coding other than video in the video profile"
                           : "DLTA video coding outside the video profile");
  ParseStatus e;
  if (v.delta.coding == DeltaCoding::kVideo) {
    // One mapping per random-access period (spec §13.6): a later unit repeats its RAU's.
    if (const VideoPeriodView* p = period_view(views_.size() - 1);
        p && (p->delta_offset != v.delta.offset || p->delta_step != v.delta.step))
      return error_at(c.offset, StreamErrorId::kInvalidDeltaMapping,
                      "DLTA mapping differs from its random-access unit's");
    e = check_zstd_frame(v.delta.mask, (samples(v.header) + 7) / 8);
    if (!e) e = check_hevc_structure(v.delta_data, unit_.random_access);
  } else {
    e = check_zstd_frame(v.delta_data, delta_raw_bytes(samples(v.header)));
  }
  if (e) return error_at(c.offset, *e);
  v.delta_offset = c.offset;
  expect_ = Expect::kAfterDelta;
  return std::nullopt;
}

// `corr` is ancillary: a decoder that skips it and one that reads it must agree on the
// unit's validity, so a malformed or misplaced one is ignored, never an error (spec §8).
void UnitBody::accept_correspondences(const RawChunk& c, UnitInfo& info) {
  const auto ignore = [&](const std::string& why) {
    info.notes.push_back(ignored("corr", c.offset, why));
  };
  if (expect_ != Expect::kAfterDelta || views_.back().has_correspondences)
    return ignore("not directly after a view's DLTA");
  ViewChunks& v = views_.back();
  v.has_correspondences = true;  // the first after a DLTA is the view's, valid or not
  std::vector<SparseCorrespondence> list;
  if (auto e = read_correspondences(c.payload, list)) return ignore(e->message);
  for (const auto& k : list)
    if (k.other_view >= unit_.view_count)
      return ignore("names view " + std::to_string(k.other_view) + " of " +
                    std::to_string(unit_.view_count));
  v.correspondences = std::move(list);
}

// `occl` likewise (spec §8.2): what can be judged without decoding is judged here, the rest
// (the samples against the view's δ) once the planes are decoded.
void UnitBody::accept_occlusion_layer(const RawChunk& c, UnitInfo& info) {
  const auto ignore = [&](const std::string& why) {
    info.notes.push_back(ignored("occl", c.offset, why));
  };
  if (expect_ != Expect::kAfterDelta || views_.back().has_occlusion)
    return ignore("not directly after a view's DLTA");
  ViewChunks& v = views_.back();
  v.has_occlusion = true;
  OcclusionLayerHeader h;
  std::span<const std::uint8_t> data;
  if (auto e = read_occlusion_layer(c.payload, h, data)) return ignore(e->message);
  if (h.width != v.header.width || h.height != v.header.height)
    return ignore("layer of " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                  " for view " + std::to_string(v.header.view_index) + " of " +
                  std::to_string(v.header.width) + "x" + std::to_string(v.header.height));
  std::uint64_t declared = 0;
  if (auto e = check_zstd_frame_within(data, occlusion_raw_max_bytes(samples(v.header)), declared))
    return ignore(e->message);
  v.occlusion = h;
  v.occlusion_data = data;
  v.occlusion_offset = c.offset;
}

// `zone` is ancillary too: a malformed one, or a second, is ignored with a note (spec §8.1).
void UnitBody::accept_viewing_zone(const RawChunk& c, UnitInfo& info) {
  ViewingZone z;
  if (zone_) {
    info.notes.push_back(ignored("zone", c.offset, "a second zone"));
  } else if (auto e = read_viewing_zone(c.payload, z)) {
    info.notes.push_back(ignored("zone", c.offset, e->message));
  } else {
    zone_ = z;
    zone_offset_ = c.offset;
  }
}

bool UnitBody::complete() const {
  return expect_ == Expect::kAfterDelta && views_.size() == unit_.view_count;
}

// The pictures of one plane sequence each: independent decoders, so the planes of a unit are
// decoded concurrently (the calling thread takes the first).
std::optional<StreamError> UnitBody::decode_video_planes(std::vector<ReferenceView>& views,
                                                         std::vector<ViewCodingInfo>& infos) {
  const bool ra = unit_.random_access;
  while (ra && video_->texture.size() < views_.size()) {
    // Each plane sequence of a view gets its decoder at the first random-access unit, on one
    // thread: the planes of a unit are decoded at once already (four for a stereo unit), and
    // the Decoder decodes the next unit while the current one renders. Wavefront threads on
    // top made a 1080p stereo unit no faster to decode and cost 2 ms more CPU.
    auto texture = HevcDecoder::open(1);
    auto delta = HevcDecoder::open(1);
    if (!texture.ok() || !delta.ok())
      return error_at(views_.front().texture_offset, StreamErrorId::kPlaneDecodeFailed,
                      "no HEVC decoder: " + (texture.ok() ? delta : texture).status().message());
    video_->texture.push_back(std::move(texture).value());
    video_->delta.push_back(std::move(delta).value());
  }
  const auto plane = [&](std::size_t task) -> std::optional<StreamError> {
    const std::size_t index = task / 2;
    const ViewChunks& v = views_[index];
    ReferenceView& rv = views[index];
    ViewCodingInfo& info = infos[index];
    const int w = rv.view.width(), h = rv.view.height();
    VideoPicture& picture = video_->pictures[task];
    if (task % 2 == 0) {
      if (ParseStatus e = video_->texture[index].decode(v.texture_data,
                                                        texture_picture_format(w, h), ra, picture))
        return error_at(v.texture_offset, e->id, "TXTR: " + e->message);
      picture_to_texture(picture, rv.texture);
      if (video_->keep_pictures) info.texture_picture = picture_bytes(picture);
      return std::nullopt;
    }
    ParseStatus e =
        video_->delta[index].decode(v.delta_data, delta_picture_format(w, h), ra, picture);
    if (!e) e = picture_to_delta(picture, v.delta.mask, v.delta, rv.delta, info.unknown_samples);
    if (e) return error_at(v.delta_offset, e->id, "DLTA: " + e->message);
    if (video_->keep_pictures) info.delta_picture = picture_bytes(picture);
    return std::nullopt;
  };
  const std::size_t tasks = 2 * views_.size();
  if (video_->pictures.size() < tasks) video_->pictures.resize(tasks);
  std::vector<std::future<std::optional<StreamError>>> others;
  for (std::size_t t = 1; t < tasks; ++t)
    others.push_back(std::async(std::launch::async, plane, t));
  std::vector<std::optional<StreamError>> errors{plane(0)};
  for (auto& f : others) errors.push_back(f.get());
  // The first failure in stream order, as a serial decoder would report it.
  for (auto& e : errors)
    if (e) return e;
  return std::nullopt;
}

std::optional<StreamError> UnitBody::decode(DecodedUnit& out) {
  std::vector<ReferenceView> views;
  std::vector<ViewCodingInfo> infos(views_.size());
  for (const ViewChunks& v : views_) {
    const View& view = *v.view;
    const int w = view.width(), h = view.height();
    views.push_back({v.header.name, view, pool_ ? pool_->image(w, h) : Image(w, h, 3),
                     pool_ ? pool_->delta(w, h) : DeltaMap(w, h), v.correspondences, std::nullopt});
  }
  if (video_)
    if (auto e = decode_video_planes(views, infos)) return e;
  for (std::size_t index = 0; index < views_.size(); ++index) {
    const ViewChunks& v = views_[index];
    ReferenceView& rv = views[index];
    ViewCodingInfo& info = infos[index];
    if (!video_) {
      ParseStatus e = v.texture.coding == TextureCoding::kJpeg
                          ? decode_texture_jpeg(v.texture_data, rv.texture)
                          : decode_texture_lossless(v.texture_data, v.texture, rv.texture);
      if (e) return error_at(v.texture_offset, e->id, "TXTR: " + e->message);
      e = decode_delta(v.delta_data, v.delta, rv.delta, info.unknown_samples);
      if (e) return error_at(v.delta_offset, e->id, "DLTA: " + e->message);
    }
    info.texture_coding = v.texture.coding;
    info.texture_predictor = v.texture.predictor;
    info.texture_subtract_green = v.texture.subtract_green;
    info.texture_bytes = v.texture_data.size() + 4;
    info.delta_predictor = v.delta.predictor;
    info.delta_video = v.delta.coding == DeltaCoding::kVideo;
    info.delta_bytes = v.delta_data.size() + 20 + (info.delta_video ? 4 + v.delta.mask.size() : 0);
    info.delta_offset = v.delta.offset;
    info.delta_step = v.delta.step;
    if (!v.occlusion_data.empty()) {
      // Profile 0's δ is within its step of the writer's; video δ has no bound (spec §8.2).
      OcclusionLayer layer;
      const ParseStatus e =
          decode_occlusion_layer(v.occlusion_data, v.occlusion, rv.delta,
                                 video_ ? 0.0 : v.delta.step, layer, info.occlusion_samples);
      if (e) {
        out.info.notes.push_back(ignored("occl", v.occlusion_offset, e->message));
        info.occlusion_samples = 0;
      } else {
        rv.occlusion = std::move(layer);
        info.occlusion_bytes = v.occlusion_data.size() + kOcclusionLayerHeaderSize;
      }
    }
    out.unit.views.push_back(std::move(rv));
    out.info.views.push_back(std::move(info));
  }
  out.unit.placement = placement_;
  out.info.random_access = unit_.random_access;
  if (zone_) {
    bool contains = true;
    for (const ReferenceView& rv : out.unit.views)
      contains = contains && zone_->contains(rv.view.C());
    if (contains)
      out.unit.zone = zone_;
    else
      out.info.notes.push_back(
          ignored("zone", zone_offset_, "it does not contain every reference centre"));
  }
  if (video_ && unit_.random_access) {
    video_->period.clear();
    for (const ViewChunks& v : views_)
      video_->period.push_back({v.header.width, v.header.height, v.delta.offset, v.delta.step});
  }
  return std::nullopt;
}

}  // namespace stereocast::bitstream_internal
