// The stereocast bitstream, version 1 (spec/bitstream.md): writing and reading `.scast`
// streams of access units.
//
// Ownership: every function returns values; nothing keeps a pointer into caller memory after
// it returns. Errors in the data are values (StreamError / Status), never exceptions or
// crashes; a reader never reads outside the bytes it was given and checks every limit in
// ReadLimits before allocating.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "stereocast/access_unit.h"
#include "stereocast/camera.h"
#include "stereocast/limits.h"
#include "stereocast/status.h"

namespace stereocast {

// ---------------------------------------------------------------------------------------
// Writing

// How a texture plane is coded (spec §6). Lossless planes decode bit-identically in every
// conforming decoder; JPEG planes conform within the error bound of spec §9.3.
// kVideo is the video profile's (spec §13): HEVC with temporal prediction, for texture and δ.
enum class TextureCoding : std::uint8_t { kLossless = 0, kJpeg = 1, kVideo = 2 };

// The spatial predictor of a lossless plane (spec §6.2): residual = sample − prediction.
enum class Predictor : std::uint8_t { kNone = 0, kLeft = 1, kMed = 2 /* LOCO-I median */ };

// The video profile (spec §13): each view's texture and δ are coded by HEVC with temporal
// prediction, in random-access periods that start with a random-access unit (an IDR picture of
// every plane, the stream header repeated). Units are buffered a period at a time, since the δ
// mapping is chosen per period, and the codec looks ahead; finish() codes what remains.
// The highest frame_rate a StreamWriter takes (units per second).
inline constexpr double kMaxVideoFrameRate = 1000;

struct VideoOptions {
  double frame_rate = 25;  // units per second, (0, kMaxVideoFrameRate]: timing, rate control
  double gop_seconds = 1;  // random-access interval; 0 = every unit (all intra)
  double bitrate = 0;      // bits/s of the whole stream; 0 = constant quality
  double quality = 28;     // constant quality of the textures, x265's CRF scale 0..51
  // δ is coded at quality − delta_quality_offset, or under a bitrate with this share of the
  // video bits (spec §13.7 informative: how the reference writer splits them).
  double delta_quality_offset = 5;
  double delta_share = 0.12;
  std::string preset = "medium";  // x265's speed preset, ultrafast .. placebo
  int threads = 0;                // per plane encoder; 0 = the codec's choice
};

struct StreamOptions {
  TimeBase time_base;
  std::optional<VideoOptions> video;  // the video profile instead of the intra Main profile
  TextureCoding texture = TextureCoding::kLossless;
  int jpeg_quality = 90;     // 1..100 (libjpeg scale), 4:2:0 chroma
  int header_interval = 30;  // access units between stream-header repetitions (>= 1)

  // δ quantisation (spec §7): δ = offset + step·code, code a 16-bit integer, per plane.
  // delta_step is in the δ units of each view's own P. The writer uses
  // step = max(delta_step, (max δ − min δ) / 65535), so the plane's range always fits; 0 means
  // "the finest step that covers the range". The decoded δ is within step/2 of the input
  // (plus float32 rounding). delta_step_for_disparity() turns a disparity precision into a step;
  // delta_step_for_plane() tells the step a plane will get, so that a tool can warn when it is
  // coarser than requested.
  double delta_step = 0;

  // Lossless plane coding choices (all decodable by every decoder; they only trade size).
  Predictor texture_predictor = Predictor::kMed;
  bool texture_subtract_green = true;  // code G, R−G, B−G instead of R, G, B
  Predictor delta_predictor = Predictor::kMed;
  int zstd_level = 9;  // 1..22
};

// The δ step whose rounding error, expressed as classic disparity between `view` and a
// rectified partner `baseline` away along U, is at most `max_error_px`: 2·err·|U|/b
// (δ = D·|U|/b, spec conventions).
double delta_step_for_disparity(const View& view, double baseline, double max_error_px);

// The δ step the writer will use for `delta` when asked for `requested_step` (spec §7.3):
// max(requested, (max δ − min δ) / 65535) over the known samples (widened by a few ulps when
// rounding would put the largest δ past code 65535; 1 when every sample is unknown). A result
// above the request means the plane's range, often one stray sample far from the rest, makes
// the whole plane coarser than asked (with a range 10⁴ times the rest's, every other sample
// lands on code 0): a tool can warn, or clean the map, before writing.
double delta_step_for_plane(const DeltaMap& delta, double requested_step);

// Accumulates access units and produces the whole stream. Every unit is coded in add(), so
// finish() only assembles; the stream header's limits are the maxima over all units.
class StreamWriter {
 public:
  explicit StreamWriter(StreamOptions options);
  ~StreamWriter();
  StreamWriter(StreamWriter&&) noexcept;
  StreamWriter& operator=(StreamWriter&&) noexcept;

  // Checks and codes one unit: at least one view and at most 65535; each texture 8-bit RGB
  // and each δ map exactly the view's size; names valid rig names; δ samples NaN (unknown)
  // or finite and >= 0; correspondences naming an existing other view. kInvalidArgument or
  // kSizeMismatch otherwise, kLimitExceeded for views holding more than
  // limits::kMaxUnitSamples samples together (the unit is then not added). Options out of
  // range also fail here.
  Status add(const AccessUnit& unit);
  // Video profile: also kInvalidArgument for a unit whose index does not follow its
  // predecessor's; kUnsupportedInput when the codec library refuses to code.
  //
  // The stream: signature, then every unit, a stream header before unit 0 and every
  // header_interval units (video profile: with every random-access unit and no other). The
  // writer is empty afterwards. A video codec failure while coding the last units leaves them
  // out and is reported by status().
  std::vector<std::uint8_t> finish();
  Status status() const;
  // For live output: the stream's bytes that are ready now (the signature and every unit coded
  // so far, in order; the video profile's lag behind add() by its period and the codec's
  // lookahead), removed from the writer; finish() then returns the rest. The first call fixes
  // the stream header: later units beyond its maxima fail in add() (kInvalidArgument).
  std::vector<std::uint8_t> take();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes bytes to a file ("-" = standard output). kIoError naming the path on failure.
Status write_stream_file(const std::string& path, const std::vector<std::uint8_t>& bytes);
// Reads a whole file ("-" = standard input). kIoError naming the path on failure.
Result<std::vector<std::uint8_t>> read_file_bytes(const std::string& path);

// ---------------------------------------------------------------------------------------
// Reading

// The stable error identifiers (spec §10). Their names (stream_error_name) are part of the
// interface: logs, tests and scripts match them.
enum class StreamErrorId : std::uint8_t {
  kBadSignature,
  kMissingSync,
  kTruncated,
  kChunkCrcMismatch,
  kChunkOverrunsUnit,
  kBadChunkLength,
  kUnknownCriticalChunk,
  kUnexpectedChunk,
  kMissingChunk,
  kUnsupportedVersion,
  kUnsupportedProfile,
  kMissingStreamHeader,
  kHeaderMismatch,
  kLimitExceeded,
  kDecodedSizeExceeded,
  kExceedsStreamLimits,
  kInvalidField,
  kInvalidCamera,
  kInvalidPlacement,
  kPlaneDecodeFailed,
  kTimestampOutOfOrder,
  kMissingRandomAccess,
  kReferenceLost,
  kInvalidDeltaMapping,
};
// "bad_signature", "missing_sync", ... as listed in spec §10.
std::string_view stream_error_name(StreamErrorId id);

// One violation of the format: what (`id`), where (`offset`, the byte offset in the stream of
// the structure at fault, spec §10) and a message for people.
struct StreamError {
  StreamErrorId id = StreamErrorId::kBadSignature;
  std::uint64_t offset = 0;
  std::string message;
};

// What a decoder is prepared to allocate (spec §11). Checked before any plane is allocated: a
// stream header beyond them refuses its stream, a unit beyond them costs that unit.
struct ReadLimits {
  int max_width = limits::kMaxSide, max_height = limits::kMaxSide;  // of one view
  int max_views = limits::kMaxViews;                                // views per unit
  // The decoded-size budget: Σ width·height over the views of one unit ("decoded_size_exceeded").
  std::uint64_t max_unit_samples = limits::kMaxUnitSamples;
  std::uint64_t max_chunk_bytes = std::uint64_t{1} << 30;  // payload bytes of one chunk
  std::uint64_t max_unit_bytes = std::uint64_t{4} << 30;   // bytes of one access unit
};

// The stream header (spec §4) in force.
struct StreamHeader {
  int version_major = 1, version_minor = 0;
  int profile = 0;
  TimeBase time_base;
  int max_width = 0, max_height = 0, max_views = 0;
};
bool operator==(const StreamHeader& a, const StreamHeader& b);

// One chunk as found in the stream (for inspection).
struct ChunkInfo {
  std::uint64_t offset = 0;  // of the chunk's length field
  std::string type;          // four ASCII characters
  std::uint32_t length = 0;  // payload bytes
};

// How one view of a unit was coded (for inspection).
struct ViewCodingInfo {
  TextureCoding texture_coding = TextureCoding::kLossless;
  Predictor texture_predictor = Predictor::kNone;
  bool texture_subtract_green = false;
  std::uint64_t texture_bytes = 0;  // TXTR payload bytes
  Predictor delta_predictor = Predictor::kNone;
  std::uint64_t delta_bytes = 0;  // DLTA payload bytes
  double delta_offset = 0, delta_step = 0;
  std::uint64_t unknown_samples = 0;
  bool delta_video = false;  // δ coded as video (spec §13.6)
  // The view's occlusion layer (spec §8.2), when it has a valid one: occl payload bytes and
  // present samples.
  std::uint64_t occlusion_bytes = 0, occlusion_samples = 0;
  // Video profile, when the reader keeps them (StreamReader::keep_pictures): the decoded
  // pictures as the HEVC decoder output them, in the byte layout of spec §9.1.
  std::vector<std::uint8_t> texture_picture, delta_picture;
};

struct UnitInfo {
  std::uint64_t stream = 0;  // which stream of the input: each signature starts one (spec §2)
  std::uint64_t offset = 0;  // of the unit's SYNC chunk
  std::uint64_t size = 0;    // bytes from SYNC to the end of the unit
  bool has_stream_header = false;
  bool random_access = false;  // video profile: a random-access unit (spec §13.1)
  std::vector<ChunkInfo> chunks;
  std::vector<ViewCodingInfo> views;
  // Informative: ancillary chunks the reader ignored because they were malformed or out of
  // place (they never damage a unit, spec §3.2), one line each with the chunk's offset.
  std::vector<std::string> notes;
};

struct DecodedUnit {
  AccessUnit unit;
  UnitInfo info;
};

// The whole of a stream read at once.
struct DecodedStream {
  std::optional<StreamHeader> header;  // the header in force for the first decoded unit
  std::vector<AccessUnit> units;       // every intact access unit, in stream order
  std::vector<UnitInfo> unit_info;     // parallel to units
  std::vector<StreamError> errors;     // every damaged part, in stream order
};

// Reads a complete input that starts with a signature: one stream, or several one after the
// other (spec §2.2; UnitInfo::stream tells them apart). Decodes every intact access unit
// and lists an error for each damaged part (a damaged unit costs only itself). Fails only
// when no unit can be decoded: then the Status (kCorruptStream, kUnsupportedVersion or
// kLimitExceeded) names the first error's id and offset.
Result<DecodedStream> read_stream(std::span<const std::uint8_t> bytes, const ReadLimits& = {},
                                  bool keep_pictures = false);

// Where a StreamReader's input begins.
enum class StartMode {
  kStreamStart,  // at the signature: anything else is an error
  kMidStream,    // anywhere (tuning in): bytes before the first SYNC, and units before the
                 // first stream header, are skipped without error
};

// An incremental reader following the decoding process of spec §10.1: bytes arrive in pieces
// of any size (a chunk may straddle pushes); next() returns each access unit as soon as it is
// complete. After damage it resynchronises at the next SYNC marker or stream start; a
// signature where a segment may begin starts a new stream. Memory held: at most one unit
// plus the bytes pushed past it.
class StreamReader {
 public:
  explicit StreamReader(ReadLimits limits = {}, StartMode mode = StartMode::kStreamStart);
  ~StreamReader();
  StreamReader(StreamReader&&) noexcept;
  StreamReader& operator=(StreamReader&&) noexcept;

  void push(std::span<const std::uint8_t> bytes);
  // No more bytes will come: a unit still incomplete is reported "truncated".
  void close();
  // The next complete access unit, or nothing when more input is needed (or, after close(),
  // when the stream is exhausted). Errors met on the way are collected in errors().
  std::optional<DecodedUnit> next();
  // True after close() once every byte has been consumed, or after a fatal error (an
  // unsupported major version): a fatal error leaves the reader dead.
  bool done() const;
  // The stream header in force in the current stream (none before its first SHDR).
  const std::optional<StreamHeader>& header() const;
  const std::vector<StreamError>& errors() const;
  // Gives back planes of a unit already used (its textures and δ planes): later units of the
  // same view sizes decode into their storage instead of fresh memory, which at 1080p saves
  // about a fifth of a unit's decoding. Optional; a few planes of each kind are kept.
  void recycle(Image texture);
  void recycle(DeltaMap delta);
  // Video profile: also return each decoded HEVC picture (ViewCodingInfo::texture_picture,
  // delta_picture), as conformance checks them. Off by default: a receiver needs only planes.
  void keep_pictures(bool keep);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The profiles of version 1 (spec §4): Main (intra only) and Video (§13).
inline constexpr int kProfileMain = 0;
inline constexpr int kProfileVideo = 1;

// The stream format version this library writes and reads.
inline constexpr int kBitstreamVersionMajor = 1;
inline constexpr int kBitstreamVersionMinor = 0;

}  // namespace stereocast
