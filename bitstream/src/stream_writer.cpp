// The writer: checks a unit, codes its planes and lays out its chunks (spec §2, §5).
#include <cmath>

#include "chunk.h"
#include "plane_coding.h"
#include "stereocast/bitstream.h"
#include "stereocast/rig_file.h"
#include "syntax.h"
#include "video_writer.h"

namespace stereocast {

using namespace bitstream_internal;

double delta_step_for_disparity(const View& view, double baseline, double max_error_px) {
  return 2.0 * max_error_px * norm(view.U()) / baseline;
}

double delta_step_for_plane(const DeltaMap& delta, double requested_step) {
  return choose_delta_quantisation(delta, requested_step, Predictor::kNone).step;
}

namespace {

Status check_options(const StreamOptions& o) {
  if (o.time_base.numerator == 0 || o.time_base.denominator == 0)
    return {ErrorCode::kInvalidArgument, "time base with a zero term"};
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100)
    return {ErrorCode::kInvalidArgument, "JPEG quality outside 1..100"};
  if (o.header_interval < 1) return {ErrorCode::kInvalidArgument, "header interval < 1"};
  if (!(std::isfinite(o.delta_step) && o.delta_step >= 0))
    return {ErrorCode::kInvalidArgument, "δ step not finite and >= 0"};
  if (o.zstd_level < 1 || o.zstd_level > 22)
    return {ErrorCode::kInvalidArgument, "zstd level outside 1..22"};
  if (o.video) return check_video_options(*o.video);
  return {};
}

// A layer is what the view hides, so each sample lies behind the view's own surface (spec §8.2).
Status check_occlusion_layer(const ReferenceView& rv, const std::string& who) {
  const OcclusionLayer& layer = *rv.occlusion;
  const int w = rv.view.width(), h = rv.view.height();
  if (layer.colour.width() != w || layer.colour.height() != h || layer.colour.channels() != 3 ||
      layer.delta.width() != w || layer.delta.height() != h || layer.delta.channels() != 1)
    return {ErrorCode::kSizeMismatch, who + ": occlusion layer is not the view's size"};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float d = layer.delta.at(x, y), main = rv.delta.at(x, y);
      if (std::isnan(d)) continue;
      const std::string at = " at (" + std::to_string(x) + ", " + std::to_string(y) + ")";
      if (!(std::isfinite(d) && d >= 0))
        return {ErrorCode::kInvalidArgument,
                who + ": occlusion layer δ" + at + " neither NaN nor finite >= 0"};
      if (!(d <= main))
        return {ErrorCode::kInvalidArgument,
                who + ": occlusion layer sample" + at +
                    (std::isnan(main) ? " where the view's δ is unknown"
                                      : " in front of the view's surface")};
    }
  return {};
}

Status check_view(const AccessUnit& unit, std::size_t v) {
  const ReferenceView& rv = unit.views[v];
  const std::string who = "view " + std::to_string(v) + " (" + rv.name + ")";
  if (!is_valid_camera_name(rv.name) || rv.name.size() > 255)
    return {ErrorCode::kInvalidArgument, who + ": name not a valid camera name of <= 255 chars"};
  const int w = rv.view.width(), h = rv.view.height();
  if (rv.texture.width() != w || rv.texture.height() != h || rv.texture.channels() != 3)
    return {ErrorCode::kSizeMismatch,
            who + ": texture is not " + std::to_string(w) + "x" + std::to_string(h) + " RGB"};
  if (rv.delta.width() != w || rv.delta.height() != h || rv.delta.channels() != 1)
    return {ErrorCode::kSizeMismatch, who + ": δ map is not the view's size"};
  for (std::size_t i = 0; i < rv.delta.size(); ++i) {
    const float d = rv.delta.data()[i];
    if (!std::isnan(d) && !(std::isfinite(d) && d >= 0))
      return {ErrorCode::kInvalidArgument, who + ": δ sample neither NaN nor finite >= 0"};
  }
  for (const auto& c : rv.correspondences)
    if (c.other_view >= unit.views.size() ||
        !(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.other_x) &&
          std::isfinite(c.other_y)))
      return {ErrorCode::kInvalidArgument,
              who + ": correspondence to a missing view or not finite"};
  if (rv.occlusion) return check_occlusion_layer(rv, who);
  return {};
}

}  // namespace

struct StreamWriter::Impl {
  StreamOptions options;
  Status options_status;
  // Each unit's AUHD chunk followed by its body; SYNC and SHDR are added by finish().
  std::vector<CodedUnit> units;
  std::unique_ptr<VideoCoder> video;  // the video profile's coder
  Status status;                      // of the last finish()
  int max_width = 0, max_height = 0, max_views = 0;
  // take(): units before `sent` are out, with the signature; the header is then fixed.
  std::size_t sent = 0;
  std::optional<std::vector<std::uint8_t>> fixed_header;

  // A unit beyond a header already sent cannot join this stream.
  Status fits_sent_header(const AccessUnit& unit) const {
    if (!fixed_header) return {};
    bool fits = static_cast<int>(unit.views.size()) <= max_views;
    for (const ReferenceView& rv : unit.views)
      fits = fits && rv.view.width() <= max_width && rv.view.height() <= max_height;
    if (fits) return {};
    return {ErrorCode::kInvalidArgument,
            "unit " + std::to_string(unit.index) + " is beyond the stream header already sent " +
                "(" + std::to_string(max_views) + " views of at most " + std::to_string(max_width) +
                "x" + std::to_string(max_height) + "): start a new stream"};
  }

  std::vector<std::uint8_t> header_payload() const {
    if (fixed_header) return *fixed_header;
    StreamHeader header;
    if (options.video) header.profile = kProfileVideo;
    header.time_base = options.time_base;
    header.max_width = std::max(max_width, 1);
    header.max_height = std::max(max_height, 1);
    header.max_views = std::max(max_views, 1);
    return write_stream_header(header);
  }

  // Units [sent, end) as segments, after the signature when nothing was sent yet.
  std::vector<std::uint8_t> segments(std::size_t end) {
    const std::vector<std::uint8_t> shdr = header_payload();
    std::vector<std::uint8_t> out;
    if (sent == 0 && !fixed_header) out.assign(kSignature.begin(), kSignature.end());
    const auto& sync = sync_chunk_bytes();
    for (std::size_t i = sent; i < end; ++i) {
      out.insert(out.end(), sync.begin(), sync.end());
      // The video profile ties the header to random-access units (spec §13.1).
      if (options.video ? units[i].random_access
                        : i % static_cast<std::size_t>(options.header_interval) == 0)
        write_chunk(out, chunk_type::kStreamHeader, shdr);
      const std::vector<std::uint8_t>& unit = units[i].bytes;
      out.insert(out.end(), unit.begin(), unit.end());
      units[i].bytes = {};  // sent: its memory is no longer needed
    }
    sent = end;
    return out;
  }

  void code_view(const ReferenceView& rv, std::size_t index, std::vector<std::uint8_t>& body) {
    write_chunk(body, chunk_type::kView, write_view_header(view_header_of(rv, index)));
    TexturePlaneHeader th;
    th.coding = options.texture;
    std::vector<std::uint8_t> data;
    if (options.texture == TextureCoding::kJpeg) {
      data = encode_texture_jpeg(rv.texture, options.jpeg_quality);
    } else {
      th.predictor = options.texture_predictor;
      th.subtract_green = options.texture_subtract_green;
      data = encode_texture_lossless(rv.texture, th, options.zstd_level);
    }
    write_chunk(body, chunk_type::kTexture, write_texture_plane(th, data));
    const DeltaPlaneHeader dh =
        choose_delta_quantisation(rv.delta, options.delta_step, options.delta_predictor);
    write_chunk(body, chunk_type::kDelta,
                write_delta_plane(dh, encode_delta(rv.delta, dh, options.zstd_level)));
    if (!rv.correspondences.empty())
      write_chunk(body, chunk_type::kCorrespondences, write_correspondences(rv.correspondences));
    if (rv.occlusion)
      write_chunk(body, chunk_type::kOcclusionLayer,
                  occlusion_layer_payload(*rv.occlusion, options.delta_step, options.zstd_level));
  }
};

Status check_zone(const AccessUnit& unit) {
  if (!unit.zone) return {};
  const ViewingZone& z = *unit.zone;
  if (!(z.min.x <= z.max.x && z.min.y <= z.max.y && z.min.z <= z.max.z) ||
      !std::isfinite(z.min.x + z.min.y + z.min.z + z.max.x + z.max.y + z.max.z))
    return {ErrorCode::kInvalidArgument, "viewing zone corners not finite with min <= max"};
  for (const ReferenceView& rv : unit.views)
    if (!z.contains(rv.view.C()))
      return {ErrorCode::kInvalidArgument,
              "the viewing zone does not contain the centre of view " + rv.name};
  return {};
}

StreamWriter::StreamWriter(StreamOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->options_status = check_options(options);
  if (options.video && impl_->options_status.ok())
    impl_->video = std::make_unique<VideoCoder>(options, impl_->units);
}
StreamWriter::~StreamWriter() = default;
StreamWriter::StreamWriter(StreamWriter&&) noexcept = default;
StreamWriter& StreamWriter::operator=(StreamWriter&&) noexcept = default;

Status StreamWriter::add(const AccessUnit& unit) {
  STEREOCAST_RETURN_IF_ERROR(impl_->options_status);
  if (unit.views.empty() || unit.views.size() > 65535)
    return {ErrorCode::kInvalidArgument, "an access unit needs 1..65535 views"};
  // The decoded-size budget (spec §11), from the sizes alone: a unit beyond it is one no
  // default decoder reads.
  std::uint64_t samples = 0;
  for (const ReferenceView& rv : unit.views)
    samples += std::uint64_t(rv.view.width()) * std::uint64_t(rv.view.height());
  if (samples > limits::kMaxUnitSamples)
    return {ErrorCode::kLimitExceeded, "the unit's views hold " + std::to_string(samples) +
                                           " samples, beyond the budget of " +
                                           std::to_string(limits::kMaxUnitSamples)};
  for (std::size_t v = 0; v < unit.views.size(); ++v)
    STEREOCAST_RETURN_IF_ERROR(check_view(unit, v));
  STEREOCAST_RETURN_IF_ERROR(impl_->fits_sent_header(unit));
  STEREOCAST_RETURN_IF_ERROR(check_zone(unit));
  if (impl_->video) {
    STEREOCAST_RETURN_IF_ERROR(impl_->video->add(unit));
    for (const ReferenceView& rv : unit.views) {
      impl_->max_width = std::max(impl_->max_width, rv.view.width());
      impl_->max_height = std::max(impl_->max_height, rv.view.height());
    }
    impl_->max_views = std::max(impl_->max_views, static_cast<int>(unit.views.size()));
    return {};
  }

  std::vector<std::uint8_t> body;
  if (unit.placement) write_chunk(body, chunk_type::kPlacement, write_placement(*unit.placement));
  for (std::size_t v = 0; v < unit.views.size(); ++v) {
    impl_->code_view(unit.views[v], v, body);
    impl_->max_width = std::max(impl_->max_width, unit.views[v].view.width());
    impl_->max_height = std::max(impl_->max_height, unit.views[v].view.height());
  }
  if (unit.zone) write_chunk(body, chunk_type::kViewingZone, write_viewing_zone(*unit.zone));

  impl_->max_views = std::max(impl_->max_views, static_cast<int>(unit.views.size()));
  UnitHeader uh;
  uh.index = unit.index;
  uh.timestamp = unit.timestamp;
  uh.view_count = static_cast<std::uint16_t>(unit.views.size());
  uh.has_placement = unit.placement.has_value();
  uh.body_bytes = body.size();
  CodedUnit coded;
  write_chunk(coded.bytes, chunk_type::kUnitHeader, write_unit_header(uh));
  coded.bytes.insert(coded.bytes.end(), body.begin(), body.end());
  impl_->units.push_back(std::move(coded));
  return {};
}

Status StreamWriter::status() const { return impl_->status; }

std::vector<std::uint8_t> StreamWriter::take() {
  std::vector<std::uint8_t> out = impl_->segments(impl_->units.size());
  if (!impl_->fixed_header) impl_->fixed_header = impl_->header_payload();
  return out;
}

std::vector<std::uint8_t> StreamWriter::finish() {
  impl_->status = impl_->video ? impl_->video->finish() : Status{};
  if (impl_->video) impl_->video = std::make_unique<VideoCoder>(impl_->options, impl_->units);
  std::vector<std::uint8_t> out = impl_->segments(impl_->units.size());
  impl_->units.clear();
  impl_->sent = 0;
  impl_->fixed_header.reset();
  impl_->max_width = impl_->max_height = impl_->max_views = 0;
  return out;
}

}  // namespace stereocast
