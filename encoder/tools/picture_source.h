// One picture input of stereocast-enc, frame by frame: a single image, a numbered sequence of
// image files (stereocast/frame_pattern.h), or a video file read through FFmpeg; and the
// frame-packed layouts that hold both views in one picture.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stereocast/frame_pattern.h"
#include "stereocast/image.h"
#include "stereocast/status.h"

namespace stereocast::enc_tool {

class PictureSource {
 public:
  // A pattern with a number field is an image sequence; a file whose name ends in a still
  // image format's extension (png, jpg, exr, tif, pgm, ...) is one image; anything else is
  // read as a video. kInvalidArgument for a bad pattern (naming `flag`), kIoError when a
  // sequence matches no file, and the errors of probe_image and VideoReader::open.
  static Result<std::unique_ptr<PictureSource>> open(const std::string& text,
                                                     const std::string& flag);
  virtual ~PictureSource() = default;

  const std::string& name() const { return name_; }  // the file or pattern, for messages
  int width() const { return width_; }
  int height() const { return height_; }
  // Frames in the input; -1 when only the end tells (a video whose container does not say).
  std::int64_t frame_count() const { return frame_count_; }
  // Frames per second (num/den) for videos that declare it; 0/1 otherwise.
  int rate_numerator() const { return rate_num_; }
  int rate_denominator() const { return rate_den_; }
  bool video() const { return video_; }
  bool has_alpha() const { return has_alpha_; }
  // The number the first frame has in its file names (0, or 1 when a sequence has no 0).
  std::int64_t first_number() const { return first_number_; }

  // The next frame as 8-bit RGB (grey replicated; 16-bit rounded as round(v·255/65535)) and,
  // for a video, its presentation time in 1/90000 s (left as it is for images). False after
  // the last frame. kSizeMismatch when a frame's size is not the first's.
  virtual Result<bool> next(Image& image, std::int64_t& ticks) = 0;
  // Passes over `count` frames (read and dropped for a video); false if the input ends first.
  virtual Result<bool> skip(std::int64_t count) = 0;
  // The files frames first .. first + count − 1 come from (for the output-is-an-input check).
  virtual std::vector<std::string> files(std::int64_t first, std::int64_t count) const = 0;

 protected:
  std::string name_;
  int width_ = 0, height_ = 0;
  std::int64_t frame_count_ = -1, first_number_ = 0;
  int rate_num_ = 0, rate_den_ = 1;
  bool video_ = false, has_alpha_ = false;
};

// How a frame-packed picture holds the two views: side by side (left view on the left) or
// top and bottom (left view on top), each at full resolution or squeezed to half (then
// stretched back, linearly, to the full width or height).
enum class Packing { kSideBySide, kSideBySideHalf, kTopAndBottom, kTopAndBottomHalf };
bool parse_packing(const std::string& text, Packing& packing);  // sbs|sbs-half|tab|tab-half

// The size of each view a `width` x `height` picture packs; kSizeMismatch naming `name` when
// the packing does not divide it (an odd width side by side, an odd height top and bottom).
Status unpacked_size(Packing packing, int width, int height, const std::string& name,
                     int& view_width, int& view_height);
// The two views of a packed picture (unpacked_size must have accepted its size).
void unpack(const Image& packed, Packing packing, Image& left, Image& right);

}  // namespace stereocast::enc_tool
