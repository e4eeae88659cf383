// Order of work for one random-access period (spec §13):
//   1. the period's units are buffered (gop_frames of them, or fewer at a change of views or
//      at the end);
//   2. each view's δ mapping is chosen over the whole period (it may not change inside one);
//   3. every unit's pictures go to the encoders, the first as IDR pictures; the chunks that do
//      not depend on the codec (VIEW, mask, corr) are laid out at once;
//   4. a unit is written when the encoders have returned all its pictures (they look ahead,
//      so this lags by their delay; finish() flushes them).
// Encoders are opened at the first period, their rates from the first period's side data.
#include "video_writer.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "chunk.h"
#include "hevc.h"
#include "plane_coding.h"
#include "syntax.h"
#include "video_planes.h"

namespace stereocast::bitstream_internal {

Status check_video_options(const VideoOptions& o) {
  if (!(std::isfinite(o.frame_rate) && o.frame_rate > 0 && o.frame_rate <= kMaxVideoFrameRate))
    return {ErrorCode::kInvalidArgument, "video frame rate outside (0, 1000]"};
  if (!(std::isfinite(o.gop_seconds) && o.gop_seconds >= 0 && o.gop_seconds <= 3600))
    return {ErrorCode::kInvalidArgument, "random-access interval outside 0..3600 s"};
  if (!(std::isfinite(o.bitrate) && o.bitrate >= 0 && o.bitrate <= 1e10))
    return {ErrorCode::kInvalidArgument, "bit rate outside 0..10 Gbit/s"};
  if (!(std::isfinite(o.quality) && o.quality >= 0 && o.quality <= 51))
    return {ErrorCode::kInvalidArgument, "video quality outside 0..51"};
  if (!(std::isfinite(o.delta_quality_offset) && std::abs(o.delta_quality_offset) <= 51))
    return {ErrorCode::kInvalidArgument, "δ quality offset outside -51..51"};
  if (!(std::isfinite(o.delta_share) && o.delta_share > 0 && o.delta_share < 1))
    return {ErrorCode::kInvalidArgument, "δ share of the bits outside (0, 1)"};
  for (const char* p : {"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow",
                        "slower", "veryslow", "placebo"})
    if (o.preset == p) return {};
  return {ErrorCode::kInvalidArgument, "unknown x265 preset '" + o.preset + "'"};
}

namespace {

// What a unit's views look like: a change starts a new period with new encoders.
struct Layout {
  std::vector<std::pair<int, int>> sizes;
  bool operator==(const Layout&) const = default;
};
Layout layout_of(const AccessUnit& u) {
  Layout l;
  for (const ReferenceView& rv : u.views) l.sizes.emplace_back(rv.view.width(), rv.view.height());
  return l;
}

// A unit between its pictures' submission and their return from the encoders.
struct PendingUnit {
  UnitHeader header;
  std::optional<Placement> placement;
  std::optional<ViewingZone> zone;
  struct View {
    ViewHeader header;
    DeltaPlaneHeader mapping;
    std::vector<std::uint8_t> mask;
    std::vector<SparseCorrespondence> correspondences;
    std::vector<std::uint8_t> occlusion;                      // the occl payload; empty: none
    std::optional<std::vector<std::uint8_t>> texture, delta;  // the HEVC access units
  };
  std::vector<View> views;
  bool complete() const {
    for (const View& v : views)
      if (!v.texture || !v.delta) return false;
    return true;
  }
};

// Bytes of a unit that are not coded pictures (framing, headers, masks, correspondences).
std::uint64_t side_bytes(const PendingUnit& u) {
  std::uint64_t n = kSyncChunkSize + kChunkOverhead + kUnitHeaderSize;
  if (u.header.random_access) n += kChunkOverhead + kStreamHeaderSize;
  if (u.placement) n += kChunkOverhead + kPlacementSize;
  for (const PendingUnit::View& v : u.views) {
    n += kChunkOverhead + 107 + v.header.name.size();               // VIEW
    n += kChunkOverhead + 4 + kChunkOverhead + 24 + v.mask.size();  // TXTR, DLTA heads
    if (!v.correspondences.empty()) n += kChunkOverhead + 4 + 18 * v.correspondences.size();
    if (!v.occlusion.empty()) n += kChunkOverhead + v.occlusion.size();
  }
  if (u.zone) n += kChunkOverhead + kViewingZoneSize;
  return n;
}

}  // namespace

struct VideoCoder::Impl {
  StreamOptions options;
  VideoOptions video;
  int gop_frames = 1;
  std::vector<CodedUnit>& out;
  std::vector<AccessUnit> period;
  std::optional<Layout> layout;  // of the encoders open
  std::vector<HevcEncoder> texture, delta;
  std::deque<PendingUnit> pending;
  std::int64_t first_pending_frame = 0;  // encoder frame number of pending.front()
  std::int64_t next_frame = 0;
  std::optional<double> side_rate;  // bits/s of side data, measured on the first period
  std::optional<std::uint64_t> last_index;

  Impl(const StreamOptions& o, std::vector<CodedUnit>& sink)
      : options(o), video(*o.video), out(sink) {
    gop_frames = std::max(1, static_cast<int>(std::lround(video.gop_seconds * video.frame_rate)));
  }

  Status open_encoders(const Layout& l) {
    texture.clear();
    delta.clear();
    const double seconds = double(period.size()) / video.frame_rate;
    double video_rate = 0;
    if (video.bitrate > 0) {
      if (!side_rate) {
        std::uint64_t bytes = 0;
        for (const PendingUnit& u : pending) bytes += side_bytes(u);
        side_rate = 8.0 * double(bytes) / seconds;
      }
      video_rate = video.bitrate - *side_rate;
      if (video_rate < 0.05 * video.bitrate)
        return {ErrorCode::kInvalidArgument,
                "a bit rate of " + std::to_string(std::llround(video.bitrate)) +
                    " bit/s leaves nothing for the pictures: the stream's side data alone " +
                    "(headers, masks, correspondences, occlusion layers) takes " +
                    std::to_string(std::llround(*side_rate)) + " bit/s"};
    }
    const double views = double(l.sizes.size());
    const int fps_den = 1001, fps_num = static_cast<int>(std::lround(video.frame_rate * 1001));
    for (const auto& [w, h] : l.sizes) {
      for (const bool is_delta : {false, true}) {
        HevcEncoderConfig c;
        c.format = is_delta ? delta_picture_format(w, h) : texture_picture_format(w, h);
        c.fps_numerator = fps_num;
        c.fps_denominator = fps_den;
        c.gop_frames = gop_frames;
        c.preset = video.preset;
        c.threads = video.threads;
        c.tune_psnr = is_delta;
        const double share = is_delta ? video.delta_share : 1 - video.delta_share;
        c.bitrate = video_rate * share / views;
        c.crf = std::clamp(video.quality - (is_delta ? video.delta_quality_offset : 0), 0.0, 51.0);
        STEREOCAST_ASSIGN_OR_RETURN(HevcEncoder e, HevcEncoder::open(c));
        (is_delta ? delta : texture).push_back(std::move(e));
      }
    }
    layout = l;
    first_pending_frame = next_frame = 0;
    return {};
  }

  // Packets back from the encoders into their units; complete units out, in order.
  void collect() {
    for (std::size_t v = 0; v < texture.size(); ++v)
      for (const bool is_delta : {false, true})
        while (auto p = (is_delta ? delta : texture)[v].receive()) {
          const std::size_t at = static_cast<std::size_t>(p->frame - first_pending_frame);
          if (at >= pending.size()) continue;  // cannot happen: one packet per picture sent
          (is_delta ? pending[at].views[v].delta : pending[at].views[v].texture) =
              std::move(p->data);
        }
    while (!pending.empty() && pending.front().complete()) {
      write(pending.front());
      pending.pop_front();
      ++first_pending_frame;
    }
  }

  void write(const PendingUnit& u) {
    std::vector<std::uint8_t> body;
    if (u.placement) write_chunk(body, chunk_type::kPlacement, write_placement(*u.placement));
    for (const PendingUnit::View& v : u.views) {
      write_chunk(body, chunk_type::kView, write_view_header(v.header));
      TexturePlaneHeader th;
      th.coding = TextureCoding::kVideo;
      write_chunk(body, chunk_type::kTexture, write_texture_plane(th, *v.texture));
      write_chunk(body, chunk_type::kDelta, write_delta_plane(v.mapping, *v.delta, v.mask));
      if (!v.correspondences.empty())
        write_chunk(body, chunk_type::kCorrespondences, write_correspondences(v.correspondences));
      if (!v.occlusion.empty()) write_chunk(body, chunk_type::kOcclusionLayer, v.occlusion);
    }
    if (u.zone) write_chunk(body, chunk_type::kViewingZone, write_viewing_zone(*u.zone));
    UnitHeader h = u.header;
    h.body_bytes = body.size();
    CodedUnit coded;
    coded.random_access = h.random_access;
    write_chunk(coded.bytes, chunk_type::kUnitHeader, write_unit_header(h));
    coded.bytes.insert(coded.bytes.end(), body.begin(), body.end());
    out.push_back(std::move(coded));
  }

  Status drain_encoders() {
    for (std::size_t v = 0; v < texture.size(); ++v) {
      STEREOCAST_RETURN_IF_ERROR(texture[v].flush());
      STEREOCAST_RETURN_IF_ERROR(delta[v].flush());
    }
    collect();
    if (!pending.empty())
      return {ErrorCode::kUnsupportedInput,
              "the encoder returned fewer pictures than it was given"};
    return {};
  }

  Status code_period() {
    if (period.empty()) return {};
    const Layout l = layout_of(period.front());
    // Step 2: the δ mapping of each view over the period.
    std::vector<DeltaPlaneHeader> mappings;
    for (std::size_t v = 0; v < l.sizes.size(); ++v) {
      std::vector<const DeltaMap*> planes;
      for (const AccessUnit& u : period) planes.push_back(&u.views[v].delta);
      mappings.push_back(choose_video_delta_mapping(planes));
    }
    const bool reopen = !layout || *layout != l;
    if (layout && reopen) STEREOCAST_RETURN_IF_ERROR(drain_encoders());
    // Step 3: side chunks now, pictures to the encoders.
    for (std::size_t i = 0; i < period.size(); ++i) {
      const AccessUnit& u = period[i];
      PendingUnit p;
      p.header.index = u.index;
      p.header.timestamp = u.timestamp;
      p.header.view_count = static_cast<std::uint16_t>(u.views.size());
      p.header.has_placement = u.placement.has_value();
      p.header.random_access = i == 0;
      p.placement = u.placement;
      p.zone = u.zone;
      for (std::size_t v = 0; v < u.views.size(); ++v) {
        PendingUnit::View pv;
        pv.header = view_header_of(u.views[v], v);
        pv.mapping = mappings[v];
        pv.mask = encode_unknown_mask(u.views[v].delta, options.zstd_level);
        pv.correspondences = u.views[v].correspondences;
        if (u.views[v].occlusion)
          pv.occlusion = occlusion_layer_payload(*u.views[v].occlusion, options.delta_step,
                                                 options.zstd_level);
        p.views.push_back(std::move(pv));
      }
      pending.push_back(std::move(p));
    }
    if (reopen) STEREOCAST_RETURN_IF_ERROR(open_encoders(l));  // pending: this period only
    for (std::size_t i = 0; i < period.size(); ++i) {
      const AccessUnit& u = period[i];
      for (std::size_t v = 0; v < u.views.size(); ++v) {
        STEREOCAST_RETURN_IF_ERROR(texture[v].send(texture_to_picture(u.views[v].texture), i == 0));
        STEREOCAST_RETURN_IF_ERROR(
            delta[v].send(delta_to_picture(u.views[v].delta, mappings[v]), i == 0));
      }
      ++next_frame;
      collect();  // step 4, as the encoders return pictures
    }
    period.clear();
    return {};
  }
};

VideoCoder::VideoCoder(const StreamOptions& options, std::vector<CodedUnit>& out)
    : impl_(std::make_unique<Impl>(options, out)) {}
VideoCoder::~VideoCoder() = default;

Status VideoCoder::add(const AccessUnit& unit) {
  Impl& s = *impl_;
  if (s.last_index && unit.index != *s.last_index + 1)
    return {ErrorCode::kInvalidArgument,
            "video profile: unit " + std::to_string(unit.index) + " does not follow unit " +
                std::to_string(*s.last_index) + " (indices count up by one)"};
  if (!s.period.empty() && layout_of(s.period.back()) != layout_of(unit))
    STEREOCAST_RETURN_IF_ERROR(s.code_period());
  s.last_index = unit.index;
  s.period.push_back(unit);
  if (static_cast<int>(s.period.size()) >= s.gop_frames) return s.code_period();
  return {};
}

Status VideoCoder::finish() {
  STEREOCAST_RETURN_IF_ERROR(impl_->code_period());
  return impl_->drain_encoders();
}

}  // namespace stereocast::bitstream_internal
