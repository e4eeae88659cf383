// The occlusion layer: where (the edge sweeps), from the other references (the splat), and
// what nobody saw (exemplar_inpaint.cpp). The geometry is argued in occlusion_layer.h.
#include "stereocast/occlusion_layer.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "exemplar_inpaint.h"

namespace stereocast {
namespace {

constexpr float kNothing = std::numeric_limits<float>::infinity();
// Background samples fitted beyond the edge to continue its δ plane.
constexpr int kPlaneFitSamples = 4;

// e = P⁻¹·(C − C') for every eye the zone's corners stand for: the warp into a virtual view
// at C' with this view's P is x̄' = x̄ + δ·e.
using EyeMoves = std::vector<Vec3>;

Status check_options(const OcclusionLayerOptions& o) {
  const auto fraction = [](double v) { return v >= 0 && v < 1; };
  if (o.max_width_px < 0 || o.width_margin_px < 0 || !(o.default_reach >= 0) ||
      !std::isfinite(o.default_reach) || o.patch_radius < 1 || o.patch_radius > 8 ||
      o.search_radius_px < 1 || !fraction(o.edge_relative_delta) ||
      !fraction(o.behind_relative_delta) || !(o.edge_parallax_px >= 0))
    return Status(ErrorCode::kInvalidArgument, "occlusion layer options out of range");
  return Status::Ok();
}

Status check_view(const ReferenceView& v, std::size_t index) {
  const std::string name = "view " + std::to_string(index) + " ('" + v.name + "')";
  const int w = v.view.width(), h = v.view.height();
  if (v.texture.width() != w || v.texture.height() != h || v.delta.width() != w ||
      v.delta.height() != h)
    return Status(ErrorCode::kSizeMismatch, name + ": texture and δ must have the view's size " +
                                                std::to_string(w) + "x" + std::to_string(h));
  if (v.texture.channels() != 3 || v.delta.channels() != 1)
    return Status(ErrorCode::kInvalidArgument, name + ": texture must be RGB and δ one channel");
  return Status::Ok();
}

// The corners of the box of eye positions: the zone, or the references' bounding box grown
// by default_reach times their largest spread.
std::array<Vec3, 8> eye_corners(const AccessUnit& unit, const OcclusionLayerOptions& o) {
  Vec3 lo, hi;
  if (unit.zone) {
    lo = unit.zone->min, hi = unit.zone->max;
  } else {
    lo = hi = unit.views.front().view.C();
    double spread = 0;
    for (const ReferenceView& a : unit.views) {
      const Vec3& c = a.view.C();
      lo = {std::min(lo.x, c.x), std::min(lo.y, c.y), std::min(lo.z, c.z)};
      hi = {std::max(hi.x, c.x), std::max(hi.y, c.y), std::max(hi.z, c.z)};
      for (const ReferenceView& b : unit.views) spread = std::max(spread, norm(c - b.view.C()));
    }
    const Vec3 grow{o.default_reach * spread, o.default_reach * spread, o.default_reach * spread};
    lo = lo - grow, hi = hi + grow;
  }
  std::array<Vec3, 8> corners;
  for (int k = 0; k < 8; ++k)
    corners[k] = {(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z};
  return corners;
}

struct Displacement {
  double x = 0, y = 0;
  bool bounded = true;  // false: some eye is level with or past one of the two points
};

// How far the foreground (δf) moves relative to the background (δb) at pixel (x, y) for the
// eye `e`: x'(δf) − x'(δb), with x'(δ) = (x + δ·e₀, y + δ·e₁) / (1 + δ·e₂).
Displacement relative_displacement(double x, double y, double df, double db, const Vec3& e) {
  const double wf = 1 + df * e.z, wb = 1 + db * e.z;
  if (!(wf > 0 && wb > 0)) return {0, 0, false};
  return {(x + df * e.x) / wf - (x + db * e.x) / wb, (y + df * e.y) / wf - (y + db * e.y) / wb};
}

// Per pixel, the layer's extent and the background δ continued to it; steps counts the
// pixels from the nearest edge that claimed the pixel (INT_MAX: none).
struct LayerExtent {
  std::vector<int> steps;
  std::vector<float> background;
};

struct SweepContext {
  const DeltaMap& delta;
  const EyeMoves& moves;
  const OcclusionLayerOptions& options;
  LayerExtent& extent;
};

bool foreground_of(float d, float background, double relative) {
  return is_known_delta(d) && d - background > relative * d;
}

// The width, in pixels along (dx, dy), that the zone uncovers behind the foreground pixel
// (x, y) next to the background δb before it; 0 when this is no occlusion edge.
int uncovered_width(const SweepContext& s, int x, int y, int dx, int dy, float df, float db) {
  const OcclusionLayerOptions& o = s.options;
  if (!is_known_delta(db) || !foreground_of(df, db, o.edge_relative_delta)) return 0;
  double along = 0, parallax = 0;
  for (const Vec3& e : s.moves) {
    const Displacement d = relative_displacement(x, y, df, db, e);
    if (!d.bounded) return o.max_width_px;
    along = std::max(along, d.x * dx + d.y * dy);
    parallax = std::max({parallax, std::abs(d.x), std::abs(d.y)});
  }
  if (!(parallax > o.edge_parallax_px) || !(along > 0)) return 0;
  return static_cast<int>(std::min<double>(o.max_width_px, std::ceil(along) + o.width_margin_px));
}

// δ per step of the background plane, fitted (least squares) over the background samples
// that precede (bx, by) along the sweep and join it as one surface.
float background_slope(const SweepContext& s, int bx, int by, int dx, int dy) {
  double st = 0, sd = 0, stt = 0, std_ = 0;
  int n = 0;
  float previous = s.delta.at(bx, by);
  for (int k = 0; k <= kPlaneFitSamples; ++k) {
    const int x = bx - k * dx, y = by - k * dy;
    if (!s.delta.contains(x, y)) break;
    const float d = s.delta.at(x, y);
    if (!is_known_delta(d) ||
        std::abs(d - previous) > s.options.edge_relative_delta * std::max(d, previous))
      break;
    const double t = -k;
    st += t, sd += d, stt += t * t, std_ += t * d, ++n;
    previous = d;
  }
  if (n < 3) return 0;
  return static_cast<float>((n * std_ - st * sd) / (n * stt - st * st));
}

// One line of pixels from (x, y) in steps of (dx, dy). Invariant: while `remaining` > 0 the
// pixel belongs to the layer of the last edge crossed, as long as it stays foreground of
// that edge's background; a later edge (a nearer surface still) takes over.
void sweep_line(const SweepContext& s, int x, int y, int dx, int dy) {
  int remaining = 0, step = 0;
  float edge_background = 0, slope = 0;
  for (int px = x, py = y; s.delta.contains(px, py); px += dx, py += dy) {
    const float d = s.delta.at(px, py);
    if (s.delta.contains(px - dx, py - dy)) {
      const float before = s.delta.at(px - dx, py - dy);
      const int width = uncovered_width(s, px, py, dx, dy, d, before);
      if (width > 0) {
        remaining = width, step = 0, edge_background = before;
        slope = background_slope(s, px - dx, py - dy, dx, dy);
      }
    }
    if (remaining == 0) continue;
    if (!foreground_of(d, edge_background, s.options.edge_relative_delta)) {
      remaining = 0;
      continue;
    }
    --remaining, ++step;
    const int i = py * s.delta.width() + px;
    if (step < s.extent.steps[i]) {
      s.extent.steps[i] = step;
      s.extent.background[i] = std::max(0.0f, edge_background + slope * float(step));
    }
  }
}

LayerExtent layer_extent(const DeltaMap& delta, const EyeMoves& moves,
                         const OcclusionLayerOptions& options) {
  const int w = delta.width(), h = delta.height();
  LayerExtent extent{std::vector<int>(std::size_t(w) * h, INT_MAX),
                     std::vector<float>(std::size_t(w) * h, 0.0f)};
  const SweepContext s{delta, moves, options, extent};
  for (int y = 0; y < h; ++y) sweep_line(s, 0, y, 1, 0), sweep_line(s, w - 1, y, -1, 0);
  for (int x = 0; x < w; ++x) sweep_line(s, x, 0, 0, 1), sweep_line(s, x, h - 1, 0, -1);
  return extent;
}

// Point-splats `other` into `self` and keeps, per layer pixel, the nearest sample that lies
// behind the main δ there. found[i] is the warped δ' (NaN where nothing landed).
void splat_other_view(const ReferenceView& self, const ReferenceView& other,
                      const LayerExtent& extent, double behind, std::vector<float>& found,
                      Image& colour) {
  const Mat3& P_inv = self.view.P_inverse();
  const Mat3 A = P_inv * other.view.P();
  const Vec3 e = P_inv * (other.view.C() - self.view.C());
  const Vec3 step = A.col(0);
  const int w = self.view.width(), h = self.view.height();
  for (int y = 0; y < other.view.height(); ++y) {
    // Invariant: row = A·(x, y, 1) for the current x.
    Vec3 row = A * Vec3{0, double(y), 1};
    const float* deltas = other.delta.row(y);
    for (int x = 0; x < other.view.width(); ++x, row = row + step) {
      const float d = deltas[x];
      if (!is_known_delta(d)) continue;
      const Vec3 h3 = row + double(d) * e;
      if (!(h3.z > 0)) continue;
      const double u = std::round(h3.x / h3.z), v = std::round(h3.y / h3.z);
      if (!(u >= 0 && v >= 0 && u < w && v < h)) continue;
      const int i = int(v) * w + int(u);
      const float warped = static_cast<float>(d / h3.z);
      if (extent.steps[i] == INT_MAX) continue;
      if (!(warped < (1 - behind) * self.delta.data()[i])) continue;
      if (!std::isnan(found[i]) && !(warped > found[i])) continue;
      found[i] = warped;
      const std::uint8_t* src = &other.texture.at(x, y);
      std::copy(src, src + 3, colour.data() + 3 * static_cast<std::ptrdiff_t>(i));
    }
  }
}

// `memory`, when given, is the farthest surface each pixel of the view showed in earlier
// frames (OcclusionLayerSequence): NaN δ where there is none.
std::optional<OcclusionLayer> build_layer(const AccessUnit& unit, std::size_t index,
                                          const EyeMoves& moves, const OcclusionLayerOptions& o,
                                          const OcclusionLayer* memory) {
  const ReferenceView& self = unit.views[index];
  const int w = self.view.width(), h = self.view.height();
  const std::size_t n = std::size_t(w) * h;
  const LayerExtent extent = layer_extent(self.delta, moves, o);
  if (std::all_of(extent.steps.begin(), extent.steps.end(), [](int s) { return s == INT_MAX; }))
    return std::nullopt;

  encoder_internal::ExemplarCanvas canvas{self.texture, DeltaMap(w, h, 1, kNothing), Mask(w, h),
                                          DeltaMap(w, h), DeltaMap(w, h)};
  std::vector<float> found(n, std::numeric_limits<float>::quiet_NaN());
  for (std::size_t j = 0; j < unit.views.size(); ++j)
    if (j != index)
      splat_other_view(self, unit.views[j], extent, o.behind_relative_delta, found, canvas.colour);

  const float behind = static_cast<float>(1 - o.behind_relative_delta);
  const float one_surface = static_cast<float>(1 + o.edge_relative_delta);
  // What this pixel showed before, when nothing now sees behind it: the background it was,
  // if it lies no nearer than the background the edge reveals (else it is an object that has
  // since moved nearer: its own past, not what it hides).
  const float not_nearer = static_cast<float>(1 + o.behind_relative_delta);
  for (std::size_t i = 0; memory && i < n; ++i) {
    const float before = memory->delta.data()[i];
    if (extent.steps[i] == INT_MAX || !std::isnan(found[i]) ||
        !(before < behind * self.delta.data()[i]) || !(before <= not_nearer * extent.background[i]))
      continue;
    found[i] = before;
    std::copy_n(memory->colour.data() + 3 * i, 3, canvas.colour.data() + 3 * i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const float main = self.delta.data()[i];
    if (extent.steps[i] == INT_MAX) {
      if (is_known_delta(main)) canvas.known.data()[i] = main;
    } else if (!std::isnan(found[i])) {
      canvas.known.data()[i] = found[i];
    } else {
      const float background = std::min(extent.background[i], behind * main);
      canvas.target.data()[i] = 1;
      canvas.target_delta.data()[i] = background;
      // Sources lie on the background surface being continued: no nearer than the facet
      // break rule's one-surface tolerance (and never past halfway to the foreground).
      canvas.limit.data()[i] = std::min(0.5f * (background + main), one_surface * background);
    }
  }
  if (o.inpaint) inpaint_exemplar(canvas, {o.patch_radius, o.search_radius_px});

  OcclusionLayer layer{Image(w, h, 3), DeltaMap(w, h, 1, kUnknownDelta)};
  for (std::size_t i = 0; i < n; ++i) {
    if (extent.steps[i] == INT_MAX || (!o.inpaint && canvas.target.data()[i])) continue;
    layer.delta.data()[i] = canvas.known.data()[i];
    std::copy_n(canvas.colour.data() + 3 * i, 3, layer.colour.data() + 3 * i);
  }
  return layer;
}

Status check_unit(const AccessUnit& unit, const OcclusionLayerOptions& options) {
  STEREOCAST_RETURN_IF_ERROR(check_options(options));
  for (std::size_t i = 0; i < unit.views.size(); ++i)
    STEREOCAST_RETURN_IF_ERROR(check_view(unit.views[i], i));
  if (unit.zone && !(is_finite(unit.zone->min) && is_finite(unit.zone->max)))
    return Status(ErrorCode::kInvalidArgument, "the viewing zone is not finite");
  return Status::Ok();
}

double grey_of(const std::uint8_t* p) { return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]; }

// Whether a camera stood still between two pictures. A camera that moves in the world (or a
// cut) changes most pixels by about what the texture changes from one pixel to the next
// (a shift of half a pixel, half that), a still one by its noise, and moving objects cover
// only part of the picture: still when the median change in time is under half the median
// change between horizontal neighbours. (A camera at rest in a rig that moves, as on a drone,
// has the same P every frame: only the pictures can tell.)
bool still_camera(const Image& before, const Image& now) {
  std::vector<double> temporal, spatial;
  for (int y = 0; y < now.height(); ++y)
    for (int x = 0; x + 1 < now.width(); ++x) {
      const double g = grey_of(&now.at(x, y));
      temporal.push_back(std::abs(g - grey_of(&before.at(x, y))));
      spatial.push_back(std::abs(grey_of(&now.at(x + 1, y)) - g));
    }
  if (temporal.empty()) return true;
  const auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  return median(temporal) <= 0.5 * median(spatial);
}

// `memories` is empty or holds one per view.
void add_layers(AccessUnit& unit, const OcclusionLayerOptions& options,
                const std::vector<OcclusionLayer>& memories) {
  if (unit.views.empty()) return;
  const std::array<Vec3, 8> corners = eye_corners(unit, options);
  std::vector<std::optional<OcclusionLayer>> layers(unit.views.size());
  for (std::size_t i = 0; i < unit.views.size(); ++i) {
    const View& v = unit.views[i].view;
    EyeMoves moves;
    for (const Vec3& c : corners) moves.push_back(v.P_inverse() * (v.C() - c));
    layers[i] = build_layer(unit, i, moves, options, memories.empty() ? nullptr : &memories[i]);
  }
  for (std::size_t i = 0; i < unit.views.size(); ++i)
    unit.views[i].occlusion = std::move(layers[i]);
}

}  // namespace

Status add_occlusion_layers(AccessUnit& unit, const OcclusionLayerOptions& options) {
  STEREOCAST_RETURN_IF_ERROR(check_unit(unit, options));
  add_layers(unit, options, {});
  return Status::Ok();
}

OcclusionLayerSequence::OcclusionLayerSequence(OcclusionLayerOptions options) : options_(options) {}

Status OcclusionLayerSequence::add(AccessUnit& unit) {
  STEREOCAST_RETURN_IF_ERROR(check_unit(unit, options_));
  const float near = static_cast<float>(1 + options_.behind_relative_delta);
  // Memory is per camera: another camera, size or view count starts afresh.
  bool same = memories_.size() == unit.views.size();
  for (std::size_t i = 0; same && i < unit.views.size(); ++i)
    same = cameras_[i].C() == unit.views[i].view.C() && cameras_[i].P() == unit.views[i].view.P() &&
           cameras_[i].width() == unit.views[i].view.width() &&
           cameras_[i].height() == unit.views[i].view.height();
  for (std::size_t i = 0; same && i < unit.views.size(); ++i)
    same = still_camera(previous_[i], unit.views[i].texture);
  if (!same) {
    memories_.clear();
    cameras_.clear();
    previous_.clear();
  }
  add_layers(unit, options_, memories_);
  std::size_t remembered = 0, samples = 0;
  if (!memories_.empty())
    for (std::size_t i = 0; i < unit.views.size(); ++i) {
      if (!unit.views[i].occlusion) continue;
      const DeltaMap& layer = unit.views[i].occlusion->delta;
      for (std::size_t k = 0; k < layer.size(); ++k) {
        if (std::isnan(layer.data()[k])) continue;
        ++samples;
        remembered += layer.data()[k] == memories_[i].delta.data()[k];
      }
    }
  remembered_fraction_ = samples ? double(remembered) / double(samples) : 0;

  // The farthest surface each pixel has shown: a surface as far as the one remembered (within
  // the tolerance) refreshes it, a farther one replaces it, a nearer one leaves it (it now
  // hides what was seen).
  if (memories_.empty())
    for (const ReferenceView& v : unit.views) {
      memories_.push_back({Image(v.view.width(), v.view.height(), 3),
                           DeltaMap(v.view.width(), v.view.height(), 1, kUnknownDelta)});
      cameras_.push_back(v.view);
    }
  previous_.clear();
  for (std::size_t i = 0; i < unit.views.size(); ++i) {
    const ReferenceView& v = unit.views[i];
    OcclusionLayer& m = memories_[i];
    for (std::size_t k = 0; k < v.delta.size(); ++k) {
      const float d = v.delta.data()[k];
      if (!is_known_delta(d) || d > near * m.delta.data()[k]) continue;  // NaN memory: taken
      m.delta.data()[k] = d;
      std::copy_n(v.texture.data() + 3 * k, 3, m.colour.data() + 3 * k);
    }
    previous_.push_back(v.texture);
  }
  return Status::Ok();
}

void OcclusionLayerSequence::reset() {
  memories_.clear();
  cameras_.clear();
  previous_.clear();
}

}  // namespace stereocast
