#include "segment_plane_repair.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/segmentation.hpp>
#include <random>
#include <utility>
#include <vector>

#include "parallel_rows.h"

namespace stereocast::encoder_internal {
namespace {

// d = a·(x − x0) + b·(y − y0) + c over the image; `valid` false: no plane.
struct DisparityPlane {
  double a = 0, b = 0, c = 0, x0 = 0, y0 = 0;
  bool valid = false;
  double at(int x, int y) const { return a * (x - x0) + b * (y - y0) + c; }
};

struct Sample {
  int x, y;
  float d;
};

// Segment labels (0 … count − 1) of every pixel, row-major.
struct Segmentation {
  std::vector<int> label;
  int count = 0;
};

Segmentation segment(const Image& image, const SegmentPlaneRepairParameters::Segmentation& how,
                     const SegmentPlaneRepairParameters& p) {
  const cv::Mat rgb(image.height(), image.width(), CV_8UC3,
                    const_cast<std::uint8_t*>(image.data()));
  cv::Mat view = rgb;
  if (how.chroma_gain > 0) {
    cv::Mat lab;
    cv::cvtColor(rgb, lab, cv::COLOR_RGB2Lab);
    std::vector<cv::Mat> channels;
    cv::split(lab, channels);
    // 8-bit a* and b* are offset by 128: scale about it.
    for (int c = 1; c < 3; ++c)
      channels[c].convertTo(channels[c], CV_8U, how.chroma_gain, 128.0 * (1.0 - how.chroma_gain));
    cv::Mat chroma;  // not into `view`: merge would write through it into the caller's image
    cv::merge(channels, chroma);
    view = chroma;
  }
  const cv::Ptr<cv::ximgproc::segmentation::GraphSegmentation> segmenter =
      cv::ximgproc::segmentation::createGraphSegmentation(p.segmentation_sigma, how.scale,
                                                          p.segmentation_min_size);
  cv::Mat labels;
  segmenter->processImage(view, labels);
  Segmentation result;
  result.label.assign(labels.ptr<int>(0), labels.ptr<int>(0) + labels.total());
  for (const int l : result.label) result.count = std::max(result.count, l + 1);
  return result;
}

// Each segment's 4-connected neighbours.
std::vector<std::vector<int>> neighbours(const Segmentation& s, int w, int h) {
  std::vector<std::vector<int>> result(s.count);
  const auto link = [&](int a, int b) {
    if (a == b) return;
    result[a].push_back(b);
    result[b].push_back(a);
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int l = s.label[std::size_t(y) * w + x];
      if (x + 1 < w) link(l, s.label[std::size_t(y) * w + x + 1]);
      if (y + 1 < h) link(l, s.label[std::size_t(y + 1) * w + x]);
    }
  }
  for (std::vector<int>& n : result) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  return result;
}

// Least squares over `samples` (centred; a small ridge keeps the slopes of a segment only a
// pixel or two wide from running away along its narrow direction).
DisparityPlane least_squares(const std::vector<Sample>& samples) {
  DisparityPlane plane;
  if (samples.empty()) return plane;
  double mx = 0, my = 0, md = 0;
  for (const Sample& s : samples) mx += s.x, my += s.y, md += s.d;
  const double n = double(samples.size());
  mx /= n, my /= n, md /= n;
  double sxx = 0, sxy = 0, syy = 0, sxd = 0, syd = 0;
  for (const Sample& s : samples) {
    const double dx = s.x - mx, dy = s.y - my, dd = s.d - md;
    sxx += dx * dx, sxy += dx * dy, syy += dy * dy, sxd += dx * dd, syd += dy * dd;
  }
  const double ridge = 1.0 + 0.01 * n;
  sxx += ridge, syy += ridge;
  const double det = sxx * syy - sxy * sxy;
  plane.a = (sxd * syy - syd * sxy) / det;
  plane.b = (syd * sxx - sxd * sxy) / det;
  plane.c = md, plane.x0 = mx, plane.y0 = my;
  plane.valid = true;
  return plane;
}

long inliers(const DisparityPlane& plane, const std::vector<Sample>& samples, double tolerance) {
  long count = 0;
  for (const Sample& s : samples) count += std::abs(plane.at(s.x, s.y) - s.d) <= tolerance;
  return count;
}

// A robust plane through a segment's samples (its reliable pixels, or all of them): the best
// of a few random three-point planes and the constant median, by inliers within 1 px,
// refitted to those inliers.
DisparityPlane fit_plane(std::vector<Sample> samples, std::uint32_t seed) {
  DisparityPlane best;
  if (samples.size() < 3) return best;
  constexpr double kTolerance = 1.0;
  std::nth_element(samples.begin(), samples.begin() + samples.size() / 2, samples.end(),
                   [](const Sample& a, const Sample& b) { return a.d < b.d; });
  best.c = samples[samples.size() / 2].d;
  best.valid = true;
  long best_inliers = inliers(best, samples, kTolerance);
  std::mt19937 random(seed);
  std::uniform_int_distribution<std::size_t> pick(0, samples.size() - 1);
  for (int trial = 0; trial < 40; ++trial) {
    const Sample &p = samples[pick(random)], &q = samples[pick(random)], &r = samples[pick(random)];
    const double ux = q.x - p.x, uy = q.y - p.y, ud = q.d - p.d;
    const double vx = r.x - p.x, vy = r.y - p.y, vd = r.d - p.d;
    const double det = ux * vy - uy * vx;
    if (std::abs(det) < 1.0) continue;
    DisparityPlane plane;
    plane.a = (ud * vy - uy * vd) / det;
    plane.b = (ux * vd - ud * vx) / det;
    plane.x0 = p.x, plane.y0 = p.y, plane.c = p.d;
    plane.valid = true;
    const long count = inliers(plane, samples, kTolerance);
    if (count > best_inliers) best = plane, best_inliers = count;
  }
  std::vector<Sample> kept;
  for (const Sample& s : samples)
    if (std::abs(best.at(s.x, s.y) - s.d) <= kTolerance) kept.push_back(s);
  return least_squares(kept);
}

// The cost of disparity d at (x, y): colour disagreement with the other view (linearly
// interpolated), truncated; a fixed occlusion cost where the match falls outside the other
// image or the other view shows a nearer surface there.
double pixel_cost(const StereoSide& side, int x, int y, double d,
                  const SegmentPlaneRepairParameters& p) {
  const double xo = x + side.sign * d;
  const int w = side.other.width();
  if (xo < 0 || xo > w - 1) return p.occlusion_cost;
  const int x0 = std::min(int(xo), w - 2);
  const double t = xo - x0;
  if (side.other_disparity.at(int(std::lround(xo)), y) > d + p.agreement.consistency_px)
    return p.occlusion_cost;
  const std::uint8_t* a = &side.other.at(x0, y);
  const std::uint8_t* b = a + 3;
  const std::uint8_t* c = &side.self.at(x, y);
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum += std::abs((1 - t) * a[k] + t * b[k] - c[k]);
  return std::min(sum / 3.0, p.truncation);
}

// The plane (among `candidates`) that explains `members` best, when it is clearly better than
// their current disparities; null otherwise.
const DisparityPlane* best_plane(const StereoSide& side, const std::vector<int>& members,
                                 const std::vector<const DisparityPlane*>& candidates,
                                 DisparityRange range, const SegmentPlaneRepairParameters& p) {
  const int w = side.self.width();
  double current = 0;
  for (const int i : members)
    current += pixel_cost(side, i % w, i / w, side.disparity.data()[i], p);
  const DisparityPlane* best = nullptr;
  double best_cost = p.improvement * current;
  for (const DisparityPlane* plane : candidates) {
    if (!plane->valid) continue;
    double cost = 0;
    for (const int i : members) {
      const double d = std::clamp(plane->at(i % w, i / w), double(range.min), double(range.max));
      cost += pixel_cost(side, i % w, i / w, d, p);
      if (cost >= best_cost) break;
    }
    if (cost < best_cost) best = plane, best_cost = cost;
  }
  return best;
}

// The pixels of segment `members` to move onto the plane fitted to all of them, with their
// new disparities: those more than planar_tolerance off it, when at least planar_share of the
// segment lies within it and the plane explains the pixels to move, in colour, at least as
// well as their current disparities. Empty otherwise.
std::vector<std::pair<int, float>> off_plane_pixels(const StereoSide& side,
                                                    const std::vector<int>& members,
                                                    std::uint32_t seed, DisparityRange range,
                                                    const SegmentPlaneRepairParameters& p) {
  const int w = side.self.width();
  std::vector<std::pair<int, float>> moves;
  if (members.size() < 3) return moves;
  std::vector<Sample> samples;
  for (const int i : members) samples.push_back({i % w, i / w, side.disparity.data()[i]});
  const DisparityPlane plane = fit_plane(samples, seed);
  if (!plane.valid ||
      double(inliers(plane, samples, p.planar_tolerance)) < p.planar_share * double(samples.size()))
    return moves;
  double on_plane = 0, now = 0;
  for (const Sample& q : samples) {
    const double d = std::clamp(plane.at(q.x, q.y), double(range.min), double(range.max));
    if (std::abs(d - q.d) <= p.planar_tolerance) continue;
    moves.push_back({q.y * w + q.x, float(d)});
    on_plane += pixel_cost(side, q.x, q.y, d, p);
    now += pixel_cost(side, q.x, q.y, q.d, p);
  }
  if (on_plane > now) moves.clear();
  return moves;
}

// One pass over one view's segments; segments are independent (they read the disparities
// as they were before the pass), so they are spread over threads.
long repair_side(StereoSide side, const Segmentation& segments,
                 const std::vector<std::vector<int>>& adjacent, DisparityRange range,
                 const SegmentPlaneRepairParameters& p) {
  const int w = side.self.width(), h = side.self.height();
  std::vector<std::vector<int>> pixels(segments.count);
  for (int i = 0; i < w * h; ++i) pixels[segments.label[i]].push_back(i);
  std::vector<std::uint8_t> is_reliable(std::size_t(w) * h);
  parallel_rows(p.threads, h, [&](int y) {
    for (int x = 0; x < w; ++x)
      is_reliable[std::size_t(y) * w + x] = side.reliable(x, y, p.agreement);
  });
  std::vector<DisparityPlane> planes(segments.count);
  std::vector<float> median(segments.count);
  parallel_rows(p.threads, segments.count, [&](int s) {
    std::vector<Sample> samples;
    for (const int i : pixels[s])
      if (is_reliable[i]) samples.push_back({i % w, i / w, side.disparity.data()[i]});
    planes[s] = fit_plane(std::move(samples), std::uint32_t(s) * 2654435761u + 1);
    if (pixels[s].empty()) return;  // a label the segmentation did not use
    std::vector<float> current;
    for (const int i : pixels[s]) current.push_back(side.disparity.data()[i]);
    std::nth_element(current.begin(), current.begin() + current.size() / 2, current.end());
    median[s] = current[current.size() / 2];
  });
  std::vector<const DisparityPlane*> chosen(segments.count, nullptr);
  parallel_rows(p.threads, segments.count, [&](int s) {
    long unreliable = 0;
    for (const int i : pixels[s]) unreliable += !is_reliable[i];
    if (pixels[s].empty() || double(unreliable) < p.unreliable_share * double(pixels[s].size()))
      return;
    std::vector<const DisparityPlane*> candidates{&planes[s]};
    for (const int n : adjacent[s]) candidates.push_back(&planes[n]);
    // Occlusion is cheap, so a plane far behind everything around would explain any segment
    // as hidden in the other view: the plane must not pass, at the segment's centroid, behind
    // the farthest of the segment's and its neighbours' median disparities.
    double farthest = median[s];
    for (const int n : adjacent[s]) farthest = std::min(farthest, double(median[n]));
    double sx = 0, sy = 0;
    for (const int i : pixels[s]) sx += i % w, sy += i / w;
    const int cx = int(sx / double(pixels[s].size())), cy = int(sy / double(pixels[s].size()));
    std::erase_if(candidates, [&](const DisparityPlane* c) {
      return c->valid && c->at(cx, cy) < farthest - p.behind_neighbours;
    });
    chosen[s] = best_plane(side, pixels[s], candidates, range, p);
  });
  // The other segments: where most of a segment lies on one plane, its pixels off that plane
  // take it, if on it they agree with the other view at least as well as they do now.
  std::vector<std::vector<std::pair<int, float>>> onto_plane(segments.count);
  parallel_rows(p.threads, segments.count, [&](int s) {
    if (chosen[s]) return;
    onto_plane[s] = off_plane_pixels(side, pixels[s], std::uint32_t(s) * 2246822519u + 7, range, p);
  });
  long changed = 0;
  for (int s = 0; s < segments.count; ++s) {
    for (const auto& [i, d] : onto_plane[s]) side.disparity.data()[i] = d, ++changed;
    if (!chosen[s]) continue;
    for (const int i : pixels[s]) {
      if (is_reliable[i]) continue;
      side.disparity.data()[i] =
          float(std::clamp(chosen[s]->at(i % w, i / w), double(range.min), double(range.max)));
      ++changed;
    }
  }
  return changed;
}

}  // namespace

long repair_segment_planes(PairDisparities& pair, const Image& left, const Image& right,
                           DisparityRange range, const SegmentPlaneRepairParameters& parameters) {
  const int w = left.width(), h = left.height();
  if (w < 2 || h < 1) return 0;  // no match can be interpolated between two columns
  // The segmentations depend on the images only: all of them at once, spread over the threads
  // (they are most of the stage's time). Index 2·level + view, the left view first.
  const int scales = int(parameters.segmentations.size());
  std::vector<Segmentation> segments(2 * std::size_t(scales));
  std::vector<std::vector<std::vector<int>>> adjacent(segments.size());
  parallel_rows(parameters.threads, 2 * scales, [&](int i) {
    segments[i] = segment(i % 2 == 0 ? left : right, parameters.segmentations[i / 2], parameters);
    adjacent[i] = neighbours(segments[i], w, h);
  });
  long changed = 0;
  for (int scale = 0; scale < scales; ++scale) {
    for (int pass = 0; pass < parameters.passes; ++pass) {
      const int i = 2 * scale + pass % 2;
      if (pass % 2 == 0)
        changed +=
            repair_side(left_side(pair, left, right), segments[i], adjacent[i], range, parameters);
      else
        changed +=
            repair_side(right_side(pair, left, right), segments[i], adjacent[i], range, parameters);
    }
  }
  return changed;
}

}  // namespace stereocast::encoder_internal
