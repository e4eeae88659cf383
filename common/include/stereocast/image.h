// Image planes shared by every part of stereocast.
//
// A thin owning container rather than cv::Mat: the decoder (the receiver) does not depend on
// OpenCV, sizes and element types are checked at compile time, and storage is one contiguous
// row-major block (stride = width * channels), so the encoder can still wrap a plane in a
// cv::Mat header without copying: cv::Mat(h, w, CV_8UC3, plane.data()).
#pragma once

#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace stereocast {

template <typename T>
class Plane {
 public:
  Plane() = default;
  Plane(int width, int height, int channels = 1, T fill = T{})
      : width_(width),
        height_(height),
        channels_(channels),
        data_(static_cast<std::size_t>(width) * height * channels, fill) {
    assert(width >= 0 && height >= 0 && channels > 0);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  bool empty() const { return data_.empty(); }
  std::size_t size() const { return data_.size(); }  // number of elements (not pixels)

  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  T* row(int y) { return data_.data() + static_cast<std::size_t>(y) * width_ * channels_; }
  const T* row(int y) const {
    return data_.data() + static_cast<std::size_t>(y) * width_ * channels_;
  }
  T& at(int x, int y, int c = 0) {
    assert(contains(x, y) && c >= 0 && c < channels_);
    return row(y)[static_cast<std::size_t>(x) * channels_ + c];
  }
  const T& at(int x, int y, int c = 0) const {
    assert(contains(x, y) && c >= 0 && c < channels_);
    return row(y)[static_cast<std::size_t>(x) * channels_ + c];
  }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  template <typename U>
  bool same_size(const Plane<U>& other) const {
    return width_ == other.width() && height_ == other.height();
  }
  void fill(T value) { std::fill(data_.begin(), data_.end(), value); }
  bool operator==(const Plane&) const = default;

 private:
  int width_ = 0, height_ = 0, channels_ = 1;
  std::vector<T> data_;
};

// Colour texture: 8-bit, interleaved RGB (3 channels).
using Image = Plane<std::uint8_t>;
// Generalized disparity, one channel. NaN marks an unknown sample.
using DeltaMap = Plane<float>;
// One byte per pixel; 0 or 1 (or 0 / 255 when written as a picture).
using Mask = Plane<std::uint8_t>;

inline constexpr float kUnknownDelta = std::numeric_limits<float>::quiet_NaN();
inline bool is_known_delta(float delta) { return std::isfinite(delta) && delta >= 0; }

}  // namespace stereocast
