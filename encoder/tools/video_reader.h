// Video files through libavformat and libavcodec (FFmpeg), decoded frame by frame into the
// encoder's 8-bit RGB. The FFmpeg headers stay in video_reader.cpp.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "stereocast/image.h"
#include "stereocast/status.h"

namespace stereocast::enc_tool {

class VideoReader {
 public:
  // kIoError for a path that is not a regular file, kUnsupportedFormat for a file FFmpeg
  // cannot open, one without a video stream or without a decoder for it, kLimitExceeded for
  // frames beyond limits::kMaxSide (checked before any frame is decoded).
  static Result<std::unique_ptr<VideoReader>> open(const std::string& path);
  ~VideoReader();
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  // The container's frame count, or -1 when it does not say (then the end tells).
  std::int64_t frame_count() const { return frame_count_; }
  // Frames per second as a fraction; 0/1 when the file gives no rate.
  int rate_numerator() const { return rate_num_; }
  int rate_denominator() const { return rate_den_; }

  // The next frame in presentation order as 8-bit RGB: grey replicated, more than 8 bits
  // rounded (round(v·255/(2^bits − 1))), YUV converted with the colour matrix and range the
  // stream declares. `ticks` is its presentation time in 1/90000 s. False at the end of the
  // stream; kUnsupportedFormat (naming the file and the frame) when decoding fails, and
  // kSizeMismatch when a frame changes size.
  Result<bool> read(Image& rgb, std::int64_t& ticks);

 private:
  struct State;
  explicit VideoReader(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
  int width_ = 0, height_ = 0;
  std::int64_t frame_count_ = -1;
  int rate_num_ = 0, rate_den_ = 1;
};

}  // namespace stereocast::enc_tool
