#include "picture_source.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <string_view>
#include <utility>

#include "stereocast/image_io.h"
#include "stereocast/limits.h"
#include "video_reader.h"

namespace stereocast::enc_tool {

namespace {

// True when `path` names an existing file; errors other than "not found" (a name too long,
// a folder without permission) are reported rather than read as "the sequence ends here".
Result<bool> exists(const std::string& path) {
  std::error_code error;
  const bool found = std::filesystem::exists(path, error);
  if (error && error != std::errc::no_such_file_or_directory)
    return Status(ErrorCode::kIoError, path + ": " + error.message());
  return found;
}

// Still-image formats OpenImageIO reads. OpenImageIO would open a video too (as its first
// frame), so a video is whatever is not one of these.
bool still_image_name(const std::string& path) {
  static constexpr std::array<std::string_view, 22> kExtensions = {
      ".png", ".jpg", ".jpeg", ".exr", ".tif",  ".tiff", ".pgm", ".ppm", ".pnm", ".pbm", ".pfm",
      ".bmp", ".tga", ".hdr",  ".dpx", ".webp", ".jp2",  ".j2k", ".sgi", ".rgb", ".psd", ".fits"};
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return std::find(kExtensions.begin(), kExtensions.end(), extension) != kExtensions.end();
}

class ImageFiles final : public PictureSource {
 public:
  static Result<std::unique_ptr<PictureSource>> open(const FramePattern& pattern,
                                                     const std::string& text) {
    auto s = std::unique_ptr<ImageFiles>(new ImageFiles(pattern));
    s->name_ = text;
    if (pattern.numbered()) {
      STEREOCAST_ASSIGN_OR_RETURN(const bool zero, exists(pattern.path(0)));
      s->first_number_ = zero ? 0 : 1;
      std::int64_t n = s->first_number_;
      for (;; ++n) {
        STEREOCAST_ASSIGN_OR_RETURN(const bool found, exists(pattern.path(n)));
        if (!found) break;
      }
      s->frame_count_ = n - s->first_number_;
      if (s->frame_count_ == 0)
        return Status(ErrorCode::kIoError, "no frame matches " + text + " (tried " +
                                               pattern.path(0) + " and " + pattern.path(1) + ")");
    } else {
      s->frame_count_ = 1;
    }
    // The size from the first frame's header, before any pixel is read.
    STEREOCAST_ASSIGN_OR_RETURN(const ImageFileInfo info,
                                probe_image(pattern.path(s->first_number_)));
    s->width_ = info.width, s->height_ = info.height, s->has_alpha_ = info.has_alpha;
    return std::unique_ptr<PictureSource>(std::move(s));
  }

  Result<bool> next(Image& image, std::int64_t&) override {
    if (position_ >= frame_count_) return false;
    const std::string path = pattern_.path(first_number_ + position_);
    STEREOCAST_ASSIGN_OR_RETURN(image, read_image(path));
    if (image.width() != width_ || image.height() != height_)
      return Status(ErrorCode::kSizeMismatch,
                    path + " is " + std::to_string(image.width()) + "x" +
                        std::to_string(image.height()) + " but the sequence's first frame is " +
                        std::to_string(width_) + "x" + std::to_string(height_));
    ++position_;
    return true;
  }
  Result<bool> skip(std::int64_t count) override {
    position_ = std::min(frame_count_, position_ + count);
    return position_ < frame_count_;
  }
  std::vector<std::string> files(std::int64_t first, std::int64_t count) const override {
    std::vector<std::string> out;
    for (std::int64_t i = first; i < std::min(frame_count_, first + count); ++i)
      out.push_back(pattern_.path(first_number_ + i));
    return out;
  }

 private:
  explicit ImageFiles(FramePattern pattern) : pattern_(std::move(pattern)) {}
  FramePattern pattern_;
  std::int64_t position_ = 0;
};

class VideoFile final : public PictureSource {
 public:
  static Result<std::unique_ptr<PictureSource>> open(const std::string& path) {
    STEREOCAST_ASSIGN_OR_RETURN(std::unique_ptr<VideoReader> reader, VideoReader::open(path));
    auto s = std::unique_ptr<VideoFile>(new VideoFile(std::move(reader)));
    s->name_ = path;
    s->video_ = true;
    s->width_ = s->reader_->width(), s->height_ = s->reader_->height();
    s->frame_count_ = s->reader_->frame_count();
    s->rate_num_ = s->reader_->rate_numerator(), s->rate_den_ = s->reader_->rate_denominator();
    return std::unique_ptr<PictureSource>(std::move(s));
  }

  Result<bool> next(Image& image, std::int64_t& ticks) override {
    return reader_->read(image, ticks);
  }
  Result<bool> skip(std::int64_t count) override {
    Image dropped;
    std::int64_t ticks = 0;
    for (std::int64_t i = 0; i < count; ++i) {
      STEREOCAST_ASSIGN_OR_RETURN(const bool more, reader_->read(dropped, ticks));
      if (!more) return false;
    }
    return true;
  }
  std::vector<std::string> files(std::int64_t, std::int64_t) const override { return {name_}; }

 private:
  explicit VideoFile(std::unique_ptr<VideoReader> reader) : reader_(std::move(reader)) {}
  std::unique_ptr<VideoReader> reader_;
};

// A -half view stretched back to twice its width (or height): each output sample is 3/4 of
// its nearer source sample and 1/4 of the next one out (linear interpolation at the pixel
// centres of a 2:1 decimation), edge samples repeated.
void stretch(const Image& half, Image& full, bool horizontal) {
  const int w = full.width(), h = full.height();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int i = horizontal ? x : y, n = horizontal ? half.width() : half.height();
      const int near = i / 2, far = std::clamp(i % 2 ? near + 1 : near - 1, 0, n - 1);
      for (int c = 0; c < 3; ++c) {
        const int a = horizontal ? half.at(near, y, c) : half.at(x, near, c);
        const int b = horizontal ? half.at(far, y, c) : half.at(x, far, c);
        full.at(x, y, c) = static_cast<std::uint8_t>((3 * a + b + 2) / 4);
      }
    }
}

Image crop(const Image& image, int x0, int y0, int w, int h) {
  Image out(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = image.at(x0 + x, y0 + y, c);
  return out;
}

}  // namespace

Result<std::unique_ptr<PictureSource>> PictureSource::open(const std::string& text,
                                                           const std::string& flag) {
  Result<FramePattern> pattern = FramePattern::parse(text);
  if (!pattern.ok())
    return Status(ErrorCode::kInvalidArgument, flag + ": " + pattern.status().message());
  if (pattern->numbered() || still_image_name(pattern->path(0)))
    return ImageFiles::open(*pattern, text);
  return VideoFile::open(pattern->path(0));
}

bool parse_packing(const std::string& text, Packing& packing) {
  const std::pair<const char*, Packing> names[] = {{"sbs", Packing::kSideBySide},
                                                   {"sbs-half", Packing::kSideBySideHalf},
                                                   {"tab", Packing::kTopAndBottom},
                                                   {"tab-half", Packing::kTopAndBottomHalf}};
  for (const auto& [name, value] : names)
    if (text == name) return packing = value, true;
  return false;
}

Status unpacked_size(Packing packing, int width, int height, const std::string& name,
                     int& view_width, int& view_height) {
  const bool side_by_side = packing == Packing::kSideBySide || packing == Packing::kSideBySideHalf;
  const int packed_side = side_by_side ? width : height;
  if (packed_side % 2 != 0)
    return Status(ErrorCode::kSizeMismatch,
                  name + " is " + std::to_string(width) + "x" + std::to_string(height) + ": " +
                      (side_by_side ? "side-by-side packing needs an even width"
                                    : "top-and-bottom packing needs an even height"));
  view_width = packing == Packing::kSideBySide ? width / 2 : width;
  view_height = packing == Packing::kTopAndBottom ? height / 2 : height;
  if (!limits::side_ok(view_width, view_height))
    return Status(ErrorCode::kLimitExceeded, name + ": its views would be " +
                                                 std::to_string(view_width) + "x" +
                                                 std::to_string(view_height) + ", beyond 1.." +
                                                 std::to_string(limits::kMaxSide));
  return Status::Ok();
}

void unpack(const Image& packed, Packing packing, Image& left, Image& right) {
  const int w = packed.width(), h = packed.height();
  const bool side_by_side = packing == Packing::kSideBySide || packing == Packing::kSideBySideHalf;
  const int hw = side_by_side ? w / 2 : w, hh = side_by_side ? h : h / 2;
  const Image a = crop(packed, 0, 0, hw, hh);
  const Image b = crop(packed, side_by_side ? hw : 0, side_by_side ? 0 : hh, hw, hh);
  if (packing == Packing::kSideBySide || packing == Packing::kTopAndBottom) {
    left = a, right = b;
    return;
  }
  left = Image(w, h, 3), right = Image(w, h, 3);
  stretch(a, left, side_by_side);
  stretch(b, right, side_by_side);
}

}  // namespace stereocast::enc_tool
