#include "view_density.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace stereocast::detail {
namespace {

constexpr int kGrid = 32;             // samples per side of a reference
constexpr int kMinSamples = 16;       // landing in view, for a magnification to be taken
constexpr double kLowQuantile = 0.1;  // the least magnified tenth decides

// The smaller singular value of the warp's Jacobian at each grid sample of `r` that lands in
// `desired`: the magnification in the direction it is least magnified.
std::vector<double> magnifications(const Reference& r, const View& desired) {
  const WarpPlan plan = WarpPlan::create(r.view(), desired);
  const int w = r.view().width(), h = r.view().height();
  std::vector<double> out;
  const auto pixel = [&](double x, double y, double d, double& px, double& py) {
    const Vec3 p = plan.warp(x, y, d);
    if (!(p.z > 0)) return false;
    px = p.x / p.z, py = p.y / p.z;
    return true;
  };
  for (int j = 0; j < kGrid; ++j)
    for (int i = 0; i < kGrid; ++i) {
      const int x = std::min(w - 2, (2 * i + 1) * w / (2 * kGrid));
      const int y = std::min(h - 2, (2 * j + 1) * h / (2 * kGrid));
      if (x < 0 || y < 0) continue;
      const float d = r.delta().at(x, y);
      if (!std::isfinite(d)) continue;
      double x0, y0, x1, y1, x2, y2;
      if (!pixel(x, y, d, x0, y0) || !pixel(x + 1, y, d, x1, y1) || !pixel(x, y + 1, d, x2, y2))
        continue;
      if (x0 < 0 || y0 < 0 || x0 > desired.width() - 1 || y0 > desired.height() - 1) continue;
      // J = [a b; c e]; σ_min² = (|J|² − √(|J|⁴ − 4 det²)) / 2.
      const double a = x1 - x0, b = x2 - x0, c = y1 - y0, e = y2 - y0;
      const double f2 = a * a + b * b + c * c + e * e, det = a * e - b * c;
      const double s2 = 0.5 * (f2 - std::sqrt(std::max(0.0, f2 * f2 - 4 * det * det)));
      out.push_back(std::sqrt(std::max(0.0, s2)));
    }
  return out;
}

// The four coarse pixels around a desired one, in the order (i, r0), (j, r0), (i, r1),
// (j, r1), split where a surface edge runs between them: `near` the samples of the nearest
// surface (all four when they are one surface), `behind` those of the nearest surface among
// the rest. NaN δ' (nothing there) is in neither.
struct Cell {
  std::uint8_t near = 0, behind = 0;
};

Cell split(const float (&d)[4], float tolerance) {
  Cell cell;
  std::uint8_t rest = 15;
  for (std::uint8_t* side : {&cell.near, &cell.behind}) {
    float hi = -std::numeric_limits<float>::infinity();
    for (int i = 0; i < 4; ++i)
      if ((rest >> i & 1) && d[i] > hi) hi = d[i];
    for (int i = 0; i < 4; ++i)
      if ((rest >> i & 1) && d[i] >= hi - tolerance * hi) *side |= std::uint8_t(1 << i);
    rest &= std::uint8_t(~*side);
  }
  return cell;
}

// A desired pixel whose four coarse neighbours are not one surface: it shows the nearest
// surface among them where that surface's samples hold at least half the bilinear weight
// `w` (the edge runs along the iso-line of that weight, not along the coarse pixels'
// borders), else the surface behind it; the samples of the surface shown are blended by their
// renormalised weights.
void across_edge(Cell cell, const float (&w)[4], const std::uint8_t* const (&c)[4],
                 const float (&d)[4], int nearest, std::uint8_t* colour, float& delta) {
  float near_weight = 0;
  for (int i = 0; i < 4; ++i)
    if (cell.near >> i & 1) near_weight += w[i];
  const unsigned shown = near_weight >= 0.5f ? cell.near : cell.behind;
  float total = 0;
  for (int i = 0; i < 4; ++i)
    if (shown >> i & 1) total += w[i];
  if (!(total > 0)) {  // the surface shown has no weight here, or no δ' anywhere
    colour[0] = c[nearest][0], colour[1] = c[nearest][1], colour[2] = c[nearest][2];
    delta = d[nearest];
    return;
  }
  float sum[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4; ++i)
    if (shown >> i & 1) {
      const float wi = w[i] / total;
      for (int ch = 0; ch < 3; ++ch) sum[ch] += wi * c[i][ch];
      sum[3] += wi * d[i];
    }
  for (int ch = 0; ch < 3; ++ch) colour[ch] = static_cast<std::uint8_t>(sum[ch] + 0.5f);
  delta = sum[3];
}

}  // namespace

int density_factor(std::span<const Reference* const> references, const View& desired,
                   int max_factor) {
  if (max_factor < 2 || references.empty()) return 1;
  double least = max_factor + 1.0;
  for (const Reference* r : references) {
    std::vector<double> m = magnifications(*r, desired);
    if (m.size() < kMinSamples) return 1;
    const auto q = m.begin() + static_cast<std::ptrdiff_t>(kLowQuantile * double(m.size()));
    std::nth_element(m.begin(), q, m.end());
    least = std::min(least, *q);
  }
  return std::clamp(static_cast<int>(std::floor(least)), 1, max_factor);
}

View coarser_view(const View& desired, int k) {
  const double c = 0.5 * (k - 1);
  const Mat3 scale = Mat3::from_rows({double(k), 0, c}, {0, double(k), c}, {0, 0, 1});
  // A finite, non-singular P times a positive scaling stays a valid view.
  return View::from_p(desired.C(), desired.P() * scale, (desired.width() + k - 1) / k,
                      (desired.height() + k - 1) / k)
      .value();
}

void upsample_forward(const WarpedImage& coarse, int k, double same_surface, int W, int H,
                      WarpedImage& out) {
  if (out.colour.width() != W || out.colour.height() != H) {  // every pixel is written below
    out.colour = Image(W, H, 3);
    out.delta = DeltaMap(W, H);
    out.holes = Mask(W, H);
  }
  const int w = coarse.colour.width(), h = coarse.colour.height();
  // The coarse pixels around desired coordinate t, and t's fraction between them.
  struct Tap {
    int i0, i1;
    float f;
  };
  const auto taps = [k](int n, int size) {
    std::vector<Tap> t(static_cast<std::size_t>(n));
    for (int x = 0; x < n; ++x) {
      const double u = (x - 0.5 * (k - 1)) / k;
      const int i = static_cast<int>(std::floor(u));
      t[std::size_t(x)] = {std::clamp(i, 0, size - 1), std::clamp(i + 1, 0, size - 1),
                           i < 0              ? 0.0f
                           : i + 1 > size - 1 ? 0.0f
                                              : float(u - i)};
    }
    return t;
  };
  const std::vector<Tap> columns = taps(W, w), rows = taps(H, h);
  // The desired columns between the same two coarse columns, as runs: [2i] columns i and
  // i + 1, [2i + 1] column i alone (the borders).
  struct Run {
    int key, begin, end;
  };
  std::vector<Run> runs;
  std::vector<int> nearest_column(static_cast<std::size_t>(W));
  for (int x = 0; x < W; ++x) {
    const Tap t = columns[std::size_t(x)];
    const int key = 2 * t.i0 + (t.i0 == t.i1);
    if (runs.empty() || runs.back().key != key) runs.push_back({key, x, x});
    runs.back().end = x + 1;
    nearest_column[std::size_t(x)] = t.f < 0.5f ? t.i0 : t.i1;
  }
  // Coarse rows brought to the desired width, each once (two are in use at a time): colour
  // (interleaved, as the output) and δ' by linear interpolation along the row, the hole flag
  // from the nearest column.
  struct WideRow {
    int index = -1;
    std::vector<float> colour, delta;
    std::vector<std::uint8_t> holes;
  };
  WideRow wide[2];
  const auto widen = [&](int i) -> const WideRow& {
    for (const WideRow& r : wide)
      if (r.index == i) return r;
    // Rows come in increasing order: the older row is the one no longer needed.
    WideRow& r = wide[0].index < wide[1].index ? wide[0] : wide[1];
    r.index = i;
    const std::uint8_t* c = coarse.colour.row(i);
    const float* d = coarse.delta.row(i);
    const std::uint8_t* holes = coarse.holes.row(i);
    r.colour.resize(3 * std::size_t(W));
    r.delta.resize(std::size_t(W));
    r.holes.resize(std::size_t(W));
    for (int x = 0; x < W; ++x) {
      const Tap t = columns[std::size_t(x)];
      for (int ch = 0; ch < 3; ++ch)
        r.colour[3 * std::size_t(x) + ch] =
            c[3 * t.i0 + ch] + t.f * float(c[3 * t.i1 + ch] - c[3 * t.i0 + ch]);
      r.delta[std::size_t(x)] = d[t.i0] + t.f * (d[t.i1] - d[t.i0]);
      r.holes[std::size_t(x)] = holes[nearest_column[std::size_t(x)]];
    }
    return r;
  };
  const float tolerance = float(same_surface);
  std::vector<Cell> cells(2 * std::size_t(w));
  int cells_for = -1;  // the coarse row pair `cells` describes, as i0·h + i1
  for (int y = 0; y < H; ++y) {
    const Tap ty = rows[std::size_t(y)];
    const std::uint8_t* c0 = coarse.colour.row(ty.i0);
    const std::uint8_t* c1 = coarse.colour.row(ty.i1);
    const float* d0 = coarse.delta.row(ty.i0);
    const float* d1 = coarse.delta.row(ty.i1);
    const float fy = ty.f;
    if (cells_for != ty.i0 * h + ty.i1) {
      cells_for = ty.i0 * h + ty.i1;
      for (int i = 0; i < w; ++i) {
        const int j = std::min(i + 1, w - 1);
        cells[2 * std::size_t(i)] = split({d0[i], d0[j], d1[i], d1[j]}, tolerance);
      }
      // A column alone is the run before the first coarse centre and the one after the last.
      for (const int i : {0, w - 1})
        cells[2 * std::size_t(i) + 1] = split({d0[i], d0[i], d1[i], d1[i]}, tolerance);
    }
    // Everywhere the bilinear blend (one pass down the row, which vectorises) ...
    const WideRow& top = widen(ty.i0);
    const WideRow& bottom = widen(ty.i1);
    std::uint8_t* colour = out.colour.row(y);
    float* delta = out.delta.row(y);
    // The bounds are local copies: W is captured by reference above, and a byte store may
    // alias anything whose address was taken (the loop would reload it and not vectorise).
    const int samples = 3 * W, width = W;
    {
      const float* t = top.colour.data();
      const float* b = bottom.colour.data();
      for (int x = 0; x < samples; ++x)
        colour[x] = static_cast<std::uint8_t>(t[x] + fy * (b[x] - t[x]) + 0.5f);
    }
    {
      const float* t = top.delta.data();
      const float* b = bottom.delta.data();
      for (int x = 0; x < width; ++x) delta[x] = t[x] + fy * (b[x] - t[x]);
    }
    std::copy(((fy < 0.5f) ? top : bottom).holes.begin(), ((fy < 0.5f) ? top : bottom).holes.end(),
              out.holes.row(y));
    // ... then the cells where an edge runs, pixel by pixel.
    for (const Run& run : runs) {
      const Cell cell = cells[std::size_t(run.key)];
      if (cell.near == 15) continue;
      for (int x = run.begin; x < run.end; ++x) {
        const Tap tx = columns[std::size_t(x)];
        const int a = tx.i0, bb = tx.i1;
        const float fx = tx.f;
        const float weights[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
        const std::uint8_t* const around[4] = {c0 + 3 * a, c0 + 3 * bb, c1 + 3 * a, c1 + 3 * bb};
        const float deltas[4] = {d0[a], d0[bb], d1[a], d1[bb]};
        const int nearest = (fy >= 0.5f ? 2 : 0) + (fx >= 0.5f ? 1 : 0);
        across_edge(cell, weights, around, deltas, nearest, colour + 3 * x, delta[x]);
      }
    }
  }
}

}  // namespace stereocast::detail
