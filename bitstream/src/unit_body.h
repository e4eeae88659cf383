// The chunk reader and the unit body (spec §5-8): the structural checks of every chunk of a
// body in stream order (phase A of spec §10.1), then the decoding of its planes (phase B).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "chunk.h"
#include "plane_pool.h"
#include "stereocast/bitstream.h"
#include "syntax.h"
#include "video_state.h"

namespace stereocast::bitstream_internal {

enum class Take { kOk, kNeedMore, kError };

// Reads the chunk at `pos`, which must end by `end`. Past `end`: kNeedMore when `end` is merely
// where the received bytes stop (`end_is_hard` false), chunk_overruns_unit when it is the
// unit's end. The checks, in order: framing present, length within the limit, payload present,
// CRC (spec §10.1). An error is located at the chunk's first byte.
Take take_chunk(std::span<const std::uint8_t> bytes, std::size_t pos, std::size_t end,
                bool end_is_hard, const ReadLimits& limits, RawChunk& out, ParseError& err);

bool is_known(const ChunkType& t);
ChunkInfo info_of(const RawChunk& c);

// The body of one unit: [PLAC] (VIEW TXTR DLTA [corr] [occl])×view_count, ancillary chunks
// anywhere. Errors are StreamErrors with offsets relative to the segment.
class UnitBody {
 public:
  // `video` is the stream's video state in the video profile (spec §13), else null;
  // `segment_at` the segment's offset in the stream (for the notes); planes come from `pool`
  // when given.
  UnitBody(const UnitHeader& unit, const StreamHeader& header, const ReadLimits& limits,
           VideoState* video, std::uint64_t segment_at, PlanePool* pool = nullptr);
  ~UnitBody();

  // Phase A: one CRC-checked chunk of the body, in stream order. Ancillary chunks never fail
  // here: one that is malformed or out of place is ignored, with a note in `info`.
  std::optional<StreamError> accept(const RawChunk& c, UnitInfo& info);
  // True once the PLAC (if flagged) and every view group are complete.
  bool complete() const;
  // Phase B: allocates and decodes the planes, view by view, texture before δ. In the video
  // profile this advances the stream's decoders (and at a random-access unit opens the period).
  std::optional<StreamError> decode(DecodedUnit& out);

 private:
  struct ViewChunks;
  enum class Expect { kPlacement, kView, kTexture, kDelta, kAfterDelta };

  std::optional<StreamError> accept_view(const RawChunk& c);
  std::optional<StreamError> accept_texture(const RawChunk& c);
  std::optional<StreamError> accept_delta(const RawChunk& c);
  std::optional<StreamError> decode_video_planes(std::vector<ReferenceView>& views,
                                                 std::vector<ViewCodingInfo>& infos);
  // The period's view a unit that is not random-access must match (null otherwise).
  const VideoPeriodView* period_view(std::size_t index) const;
  void accept_correspondences(const RawChunk& c, UnitInfo& info);
  void accept_viewing_zone(const RawChunk& c, UnitInfo& info);
  void accept_occlusion_layer(const RawChunk& c, UnitInfo& info);

  const UnitHeader& unit_;
  const StreamHeader& header_;
  const ReadLimits& limits_;
  VideoState* video_;
  std::uint64_t segment_at_;
  PlanePool* pool_;
  // "<type> at byte <stream offset> ignored: <why>", for UnitInfo::notes.
  std::string ignored(const char* type, std::size_t offset, const std::string& why) const;
  Expect expect_;
  std::optional<Placement> placement_;
  std::optional<ViewingZone> zone_;  // as read: the reference centres are checked at the end
  std::size_t zone_offset_ = 0;
  std::vector<ViewChunks> views_;
  std::uint64_t samples_ = 0;  // Σ width·height of the views so far (the decoded-size budget)
};

}  // namespace stereocast::bitstream_internal
