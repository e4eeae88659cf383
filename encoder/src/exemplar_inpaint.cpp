#include "exemplar_inpaint.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <vector>

namespace stereocast::encoder_internal {
namespace {

constexpr float kNothing = std::numeric_limits<float>::infinity();
// Added to the isophote term so that, where the front meets no structure, confidence alone
// orders the fill (the paper's product would be zero there for every pixel).
constexpr double kFlatPriority = 1e-3;

struct FrontEntry {
  double priority;
  int index;
  std::uint32_t stamp;
  bool operator<(const FrontEntry& o) const {
    return priority != o.priority ? priority < o.priority : index > o.index;
  }
};

struct KnownPixel {
  std::ptrdiff_t offset;  // from the patch centre, in colour elements
  int rgb[3];
};

class Inpainter {
 public:
  Inpainter(ExemplarCanvas& canvas, const ExemplarOptions& options)
      : c_(canvas),
        w_(canvas.colour.width()),
        h_(canvas.colour.height()),
        r_(options.patch_radius),
        search_(options.search_radius),
        grey_(pixels()),
        confidence_(pixels()),
        patch_max_(pixels(), kNothing),
        pending_(pixels(), 0),
        stamp_(pixels(), 0) {
    for (int i = 0; i < pixels(); ++i) {
      const std::uint8_t* rgb = c_.colour.data() + 3 * static_cast<std::ptrdiff_t>(i);
      grey_[i] = float(rgb[0] + rgb[1] + rgb[2]) / 3.0f;
      confidence_[i] = c_.known.data()[i] < kNothing ? 1.0f : 0.0f;
      pending_[i] = c_.target.data()[i];
    }
    for (int y = r_; y < h_ - r_; ++y)
      for (int x = r_; x < w_ - r_; ++x) update_patch_max(x, y);
  }

  void run() {
    for (int i = 0; i < pixels(); ++i)
      if (pending_[i]) push_if_front(i % w_, i / w_);
    while (!front_.empty()) {
      const FrontEntry top = front_.top();
      front_.pop();
      if (!pending_[top.index] || top.stamp != stamp_[top.index]) continue;
      fill_patch(top.index % w_, top.index / w_);
    }
    fill_unreached();
  }

 private:
  int pixels() const { return w_ * h_; }
  float known(int x, int y) const { return c_.known.at(x, y); }
  bool usable(int x, int y, float limit) const {
    return c_.colour.contains(x, y) && known(x, y) <= limit;
  }

  // Invariant: patch_max_ at (x, y) is the largest known δ over the patch centred there, and
  // +inf for centres whose patch leaves the image, so one comparison admits a source.
  void update_patch_max(int x, int y) {
    float m = -kNothing;
    for (int dy = -r_; dy <= r_; ++dy) {
      const float* row = c_.known.row(y + dy);
      for (int dx = -r_; dx <= r_; ++dx) m = std::max(m, row[x + dx]);
    }
    patch_max_[y * w_ + x] = m;
  }

  bool on_front(int x, int y, float limit) const {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if ((dx || dy) && usable(x + dx, y + dy, limit)) return true;
    return false;
  }

  void push_if_front(int x, int y) {
    const float limit = c_.limit.at(x, y);
    if (!on_front(x, y, limit)) return;
    const int i = y * w_ + x;
    front_.push({priority(x, y, limit), i, ++stamp_[i]});
  }

  double priority(int x, int y, float limit) const {
    double best_gx = 0, best_gy = 0, best_g2 = -1;
    for (int dy = -r_; dy <= r_; ++dy)
      for (int dx = -r_; dx <= r_; ++dx) {
        const int qx = x + dx, qy = y + dy;
        if (!usable(qx, qy, limit)) continue;
        // The strongest isophote among known pixels whose neighbours are known too.
        if (!usable(qx - 1, qy, limit) || !usable(qx + 1, qy, limit) ||
            !usable(qx, qy - 1, limit) || !usable(qx, qy + 1, limit))
          continue;
        const double gx = 0.5 * (grey_[qy * w_ + qx + 1] - grey_[qy * w_ + qx - 1]);
        const double gy = 0.5 * (grey_[(qy + 1) * w_ + qx] - grey_[(qy - 1) * w_ + qx]);
        if (gx * gx + gy * gy > best_g2) best_gx = gx, best_gy = gy, best_g2 = gx * gx + gy * gy;
      }
    // The front's normal: the Sobel gradient of the known indicator.
    const auto k = [&](int dx, int dy) { return usable(x + dx, y + dy, limit) ? 1.0 : 0.0; };
    const double nx = (k(1, -1) + 2 * k(1, 0) + k(1, 1)) - (k(-1, -1) + 2 * k(-1, 0) + k(-1, 1));
    const double ny = (k(-1, 1) + 2 * k(0, 1) + k(1, 1)) - (k(-1, -1) + 2 * k(0, -1) + k(1, -1));
    const double n = std::hypot(nx, ny);
    double data = 0;
    if (n > 0 && best_g2 > 0) data = std::abs(-best_gy * nx + best_gx * ny) / n / 255.0;
    return patch_confidence(x, y, limit) * (data + kFlatPriority);
  }

  void fill_patch(int x, int y) {
    const float limit = c_.limit.at(x, y);
    const double conf = patch_confidence(x, y, limit);
    std::vector<KnownPixel> known_pixels;
    std::vector<std::ptrdiff_t> fills;  // pixel offsets from the centre
    for (int dy = -r_; dy <= r_; ++dy)
      for (int dx = -r_; dx <= r_; ++dx) {
        const int qx = x + dx, qy = y + dy;
        if (!c_.colour.contains(qx, qy)) continue;
        const std::ptrdiff_t off = std::ptrdiff_t(dy) * w_ + dx;
        if (pending_[qy * w_ + qx]) {
          fills.push_back(off);
        } else if (known(qx, qy) <= limit) {
          const std::uint8_t* rgb = &c_.colour.at(qx, qy);
          known_pixels.push_back({3 * off, {rgb[0], rgb[1], rgb[2]}});
        }
      }
    const int source = best_source(x, y, limit, known_pixels);
    const int centre = y * w_ + x;
    if (source < 0) {
      // No background patch in reach: the centre alone takes the mean of its known pixels.
      int sum[3] = {0, 0, 0};
      for (const KnownPixel& k : known_pixels)
        for (int ch = 0; ch < 3; ++ch) sum[ch] += k.rgb[ch];
      const int n = std::max<int>(1, static_cast<int>(known_pixels.size()));
      std::uint8_t rgb[3];
      for (int ch = 0; ch < 3; ++ch) rgb[ch] = static_cast<std::uint8_t>((sum[ch] + n / 2) / n);
      settle(centre, rgb, conf);
    } else {
      for (const std::ptrdiff_t off : fills)
        settle(static_cast<int>(centre + off),
               c_.colour.data() + 3 * (static_cast<std::ptrdiff_t>(source) + off), conf);
    }
    refresh_around(x, y);
  }

  double patch_confidence(int x, int y, float limit) const {
    double conf = 0;
    for (int dy = -r_; dy <= r_; ++dy)
      for (int dx = -r_; dx <= r_; ++dx)
        if (usable(x + dx, y + dy, limit)) conf += confidence_[(y + dy) * w_ + x + dx];
    return conf / double((2 * r_ + 1) * (2 * r_ + 1));
  }

  // The centre of the background patch, fully inside the image and within the search
  // window, that best matches the target's known pixels (least SSD, ties to the first in
  // scan order); -1 if there is none.
  int best_source(int x, int y, float limit, const std::vector<KnownPixel>& known_pixels) const {
    const int x0 = std::max(r_, x - search_), x1 = std::min(w_ - 1 - r_, x + search_);
    const int y0 = std::max(r_, y - search_), y1 = std::min(h_ - 1 - r_, y + search_);
    long long best = std::numeric_limits<long long>::max();
    int best_index = -1;
    const std::uint8_t* colour = c_.colour.data();
    for (int sy = y0; sy <= y1; ++sy)
      for (int sx = x0; sx <= x1; ++sx) {
        const int s = sy * w_ + sx;
        if (!(patch_max_[s] <= limit)) continue;
        const std::uint8_t* base = colour + 3 * static_cast<std::ptrdiff_t>(s);
        long long ssd = 0;
        for (const KnownPixel& k : known_pixels) {
          const std::uint8_t* p = base + k.offset;
          const int d0 = p[0] - k.rgb[0], d1 = p[1] - k.rgb[1], d2 = p[2] - k.rgb[2];
          ssd += d0 * d0 + d1 * d1 + d2 * d2;
          if (ssd >= best) break;
        }
        if (ssd < best) best = ssd, best_index = s;
      }
    return best_index;
  }

  void settle(int i, const std::uint8_t* rgb, double conf) {
    std::uint8_t* dst = c_.colour.data() + 3 * static_cast<std::ptrdiff_t>(i);
    dst[0] = rgb[0], dst[1] = rgb[1], dst[2] = rgb[2];
    grey_[i] = float(rgb[0] + rgb[1] + rgb[2]) / 3.0f;
    confidence_[i] = static_cast<float>(conf);
    c_.known.data()[i] = c_.target_delta.data()[i];
    pending_[i] = 0;
  }

  // After a fill at (x, y): sources whose patches overlap it and front pixels whose
  // patches (or gradient neighbours) overlap it change.
  void refresh_around(int x, int y) {
    const int reach = 2 * r_ + 1;
    for (int qy = std::max(r_, y - reach); qy <= std::min(h_ - 1 - r_, y + reach); ++qy)
      for (int qx = std::max(r_, x - reach); qx <= std::min(w_ - 1 - r_, x + reach); ++qx)
        update_patch_max(qx, qy);
    for (int qy = std::max(0, y - reach); qy <= std::min(h_ - 1, y + reach); ++qy)
      for (int qx = std::max(0, x - reach); qx <= std::min(w_ - 1, x + reach); ++qx)
        if (pending_[qy * w_ + qx]) push_if_front(qx, qy);
  }

  void fill_unreached() {
    for (bool changed = true; changed;) {
      changed = false;
      for (int y = 0; y < h_; ++y)
        for (int x = 0; x < w_; ++x) {
          if (!pending_[y * w_ + x]) continue;
          int sum[3] = {0, 0, 0}, n = 0;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int qx = x + dx, qy = y + dy;
              if (!usable(qx, qy, c_.limit.at(x, y)) || pending_[qy * w_ + qx]) continue;
              const std::uint8_t* rgb = &c_.colour.at(qx, qy);
              for (int ch = 0; ch < 3; ++ch) sum[ch] += rgb[ch];
              ++n;
            }
          if (n == 0) continue;
          std::uint8_t rgb[3];
          for (int ch = 0; ch < 3; ++ch) rgb[ch] = static_cast<std::uint8_t>((sum[ch] + n / 2) / n);
          settle(y * w_ + x, rgb, 0);
          changed = true;
        }
    }
    for (int i = 0; i < pixels(); ++i)
      if (pending_[i]) {
        std::uint8_t black[3] = {0, 0, 0};
        settle(i, black, 0);
      }
  }

  ExemplarCanvas& c_;
  int w_, h_, r_, search_;
  std::vector<float> grey_, confidence_, patch_max_;
  std::vector<std::uint8_t> pending_;
  std::vector<std::uint32_t> stamp_;
  std::priority_queue<FrontEntry> front_;
};

}  // namespace

void inpaint_exemplar(ExemplarCanvas& canvas, const ExemplarOptions& options) {
  assert(canvas.colour.channels() == 3 && canvas.known.same_size(canvas.colour) &&
         canvas.target.same_size(canvas.colour) && canvas.target_delta.same_size(canvas.colour) &&
         canvas.limit.same_size(canvas.colour) && options.patch_radius >= 1);
  if (canvas.colour.empty()) return;
  Inpainter(canvas, options).run();
}

}  // namespace stereocast::encoder_internal
