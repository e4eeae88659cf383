// HEVC pictures of the video profile (spec §13) through libavcodec: x265 (its libx265 wrapper)
// encodes, libavcodec's own HEVC decoder decodes. Nothing of libavcodec leaks out of the .cpp
// files: this header is the seam, so another HEVC library can take either side.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "stereocast/image.h"
#include "stereocast/status.h"
#include "syntax.h"

namespace stereocast::bitstream_internal {

using SamplePlane = Plane<std::uint16_t>;

// One picture as the video decoder outputs it (spec §13.4): luma, and for 4:2:0 the two chroma
// planes of ⌈w/2⌉×⌈h/2⌉ samples (empty for 4:0:0). Samples hold `bit_depth` bits.
struct VideoPicture {
  SamplePlane y, cb, cr;
  int bit_depth = 8;
  bool monochrome() const { return cb.empty(); }
};

// The format every picture of one plane sequence has (spec §13.3).
struct PictureFormat {
  int width = 0, height = 0;  // luma samples: the view's, rounded up to even and to >= 64
  bool monochrome = false;    // 4:0:0 (δ) instead of 4:2:0 (texture)
  int bit_depth = 8;
};
PictureFormat texture_picture_format(int view_width, int view_height);
PictureFormat delta_picture_format(int view_width, int view_height);

struct HevcEncoderConfig {
  PictureFormat format;
  int fps_numerator = 25, fps_denominator = 1;
  int gop_frames = 25;  // a random-access (IDR) picture every gop_frames pictures
  double bitrate = 0;   // bits/s of this plane sequence; 0 = constant quality
  double crf = 28;      // x265's constant rate factor, when bitrate is 0
  std::string preset = "medium";
  bool tune_psnr = false;  // δ: no psycho-visual tools, only fidelity counts
  int threads = 0;         // 0 = x265's choice
};

struct HevcPacket {
  std::vector<std::uint8_t> data;  // one access unit, Annex B byte stream
  std::int64_t frame = 0;          // index of the picture it codes
  bool random_access = false;
};

// One plane sequence. Pictures go in in order; packets come out in the same order (no
// reordering: no B pictures), after the encoder's lookahead delay.
class HevcEncoder {
 public:
  static Result<HevcEncoder> open(const HevcEncoderConfig& config);
  HevcEncoder(HevcEncoder&&) noexcept;
  HevcEncoder& operator=(HevcEncoder&&) noexcept;
  ~HevcEncoder();

  // `picture` must have the configured format. `random_access` forces an IDR picture.
  Status send(const VideoPicture& picture, bool random_access);
  // No more pictures: every remaining packet becomes available to receive().
  Status flush();
  std::optional<HevcPacket> receive();

 private:
  struct Impl;
  explicit HevcEncoder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// One plane sequence's decoder state (its reference pictures). A random-access picture starts
// afresh; decode() outputs the picture of each access unit at once.
class HevcDecoder {
 public:
  static Result<HevcDecoder> open(int threads);
  HevcDecoder(HevcDecoder&&) noexcept;
  HevcDecoder& operator=(HevcDecoder&&) noexcept;
  ~HevcDecoder();

  // plane_decode_failed unless `data` decodes without error to exactly one picture of `format`.
  // A random-access picture first empties the decoder (its references, any damage before).
  ParseStatus decode(std::span<const std::uint8_t> data, const PictureFormat& format,
                     bool random_access, VideoPicture& out);

 private:
  struct Impl;
  explicit HevcDecoder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The structure of spec §13.2, checked without decoding: an Annex B byte stream of NAL units of
// layer 0 with the types the profile allows, holding one picture; a random-access picture has
// a VPS, SPS and PPS before its first slice and only IDR slices.
ParseStatus check_hevc_structure(std::span<const std::uint8_t> data, bool random_access);

// Sets libavcodec's log level to quiet unless the application chose one (once per process).
void quiet_codec_logs();

}  // namespace stereocast::bitstream_internal
