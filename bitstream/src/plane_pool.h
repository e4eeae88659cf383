// Planes a reader's user gave back (StreamReader::recycle), for later units of the same size
// to decode into: every decoder writes every sample, so what they held does not matter, and
// reused storage spares the fresh pages (at 1080p about a fifth of a unit's decoding).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "stereocast/image.h"

namespace stereocast::bitstream_internal {

class PlanePool {
 public:
  // A plane of the size, reused when one was given back, else new.
  Image image(int width, int height) { return take(images_, width, height, 3); }
  DeltaMap delta(int width, int height) { return take(deltas_, width, height, 1); }
  void give(Image&& p) { keep(images_, std::move(p)); }
  void give(DeltaMap&& p) { keep(deltas_, std::move(p)); }

 private:
  // A stereo pair's textures and δ planes, with one unit's in flight (decoded ahead).
  static constexpr std::size_t kMaxKept = 8;

  template <typename T>
  static Plane<T> take(std::vector<Plane<T>>& kept, int width, int height, int channels) {
    for (std::size_t i = 0; i < kept.size(); ++i)
      if (kept[i].width() == width && kept[i].height() == height &&
          kept[i].channels() == channels) {
        Plane<T> p = std::move(kept[i]);
        kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(i));
        return p;
      }
    return Plane<T>(width, height, channels);
  }
  template <typename T>
  static void keep(std::vector<Plane<T>>& kept, Plane<T>&& p) {
    if (p.empty()) return;
    if (kept.size() == kMaxKept) kept.erase(kept.begin());  // the oldest size goes first
    kept.push_back(std::move(p));
  }

  std::vector<Image> images_;
  std::vector<DeltaMap> deltas_;
};

}  // namespace stereocast::bitstream_internal
