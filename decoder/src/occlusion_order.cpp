// Occlusion-compatible enumeration (McMillan & Bishop §2.2, spec/conventions.md,
// "Occlusion-compatible order").
#include <algorithm>
#include <cmath>

#include "stereocast/warp.h"

namespace stereocast {
namespace {

// The index of the pixel (or cell) at or left of the epipole coordinate e / w, clamped to
// [lo, hi]. Clamping in double first keeps a far epipole (w ≈ 0) from overflowing int.
int split_index(double e, double w, int lo, int hi) {
  const double s = std::floor(e / w);
  return static_cast<int>(std::clamp(s, static_cast<double>(lo), static_cast<double>(hi)));
}

void add_run(std::vector<IndexRun>& runs, int begin, int end, int step) {
  const IndexRun run{begin, end, step};
  if (run.size() > 0) runs.push_back(run);
}

// Epipole at infinity (w = 0) in direction e along this axis: paint toward that direction.
std::vector<IndexRun> runs_toward_direction(double e, int count) {
  std::vector<IndexRun> runs;
  if (e < 0)
    add_run(runs, count - 1, -1, -1);
  else
    add_run(runs, 0, count, +1);
  return runs;
}

// One axis of the pixel order; n pixels, epipole coordinate e / w.
std::vector<IndexRun> pixel_runs(double e, double w, int n) {
  if (w == 0) return runs_toward_direction(e, n);
  const int k = split_index(e, w, -1, n - 1);
  std::vector<IndexRun> runs;
  if (w > 0) {  // toward the epipole, from both ends
    add_run(runs, 0, k + 1, +1);
    add_run(runs, n - 1, k, -1);
  } else {  // away from the epipole, from it outward
    add_run(runs, k, -1, -1);
    add_run(runs, k + 1, n, +1);
  }
  return runs;
}

// One axis of the facet order; n pixels make m = n − 1 cells, cell i spans [i, i+1].
std::vector<IndexRun> facet_runs(double e, double w, int n) {
  const int m = n - 1;
  if (m <= 0) return {};
  if (w == 0) return runs_toward_direction(e, m);
  const int k = split_index(e, w, -1, m);  // the cell holding the epipole, if 0 <= k < m
  const bool shared = k >= 0 && k < m;
  std::vector<IndexRun> runs;
  if (w > 0) {
    add_run(runs, 0, std::max(k, 0), +1);          // cells left of the shared one, toward it
    add_run(runs, m - 1, std::min(k, m - 1), -1);  // cells right of it, toward it
    if (shared) add_run(runs, k, k + 1, +1);       // the shared cell last
  } else {
    if (shared) add_run(runs, k, k + 1, +1);    // the shared cell first
    add_run(runs, std::min(k, m) - 1, -1, -1);  // then away from it on both sides
    add_run(runs, std::max(k + 1, 0), m, +1);
  }
  return runs;
}

}  // namespace

OcclusionOrder OcclusionOrder::for_pixels(const Vec3& epipole, int width, int height) {
  return {pixel_runs(epipole.x, epipole.z, width), pixel_runs(epipole.y, epipole.z, height)};
}

OcclusionOrder OcclusionOrder::for_facets(const Vec3& epipole, int width, int height) {
  return {facet_runs(epipole.x, epipole.z, width), facet_runs(epipole.y, epipole.z, height)};
}

}  // namespace stereocast
