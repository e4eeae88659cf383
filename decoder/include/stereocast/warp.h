// The warp engine: McMillan's image warp with occlusion-compatible enumeration.
//
// A reference image (view, colour, generalized disparity δ) is re-projected to a desired
// view (C', P') with x̄' = A·x̄ + δ·e, A = P'⁻¹·P, e = P'⁻¹·(C − C'). Visibility needs no
// Z-buffer: samples are painted in an order that depends only on C, P and C' (the epipole),
// so that of two samples that land on one ray from C', the nearer one is painted last.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "stereocast/camera.h"
#include "stereocast/image.h"
#include "stereocast/status.h"

namespace stereocast {

// A reference view with its colour and δ planes, all of the view's size.
class Reference {
 public:
  // kSizeMismatch when the colour or δ plane does not have the view's size; kInvalidArgument
  // when the colour is not 3-channel or δ not 1-channel. δ may hold NaN (unknown, skipped)
  // and 0 (points at infinity); negative δ is treated as unknown.
  static Result<Reference> create(View view, Image colour, DeltaMap delta);

  const View& view() const { return view_; }
  const Image& colour() const { return colour_; }
  const DeltaMap& delta() const { return delta_; }

  // The view's occlusion layer (spec/bitstream.md §8.2): what its planes hide behind their
  // depth edges, as a second reference of the same view (NaN δ where it has no sample). A
  // synthesis warps it into the holes the main planes leave. Errors as create().
  Status set_occlusion_layer(Image colour, DeltaMap delta);
  const Reference* occlusion_layer() const { return occlusion_.get(); }

  // The colour and δ planes moved out, the reference left empty: for a caller that corrects
  // them in place or gives them back to the reader for reuse (StreamReader::recycle).
  struct Planes {
    Image colour;
    DeltaMap delta;
  };
  Planes release() &&;

 private:
  Reference(View v, Image c, DeltaMap d)
      : view_(std::move(v)), colour_(std::move(c)), delta_(std::move(d)) {}
  View view_;
  Image colour_;
  DeltaMap delta_;
  std::shared_ptr<const Reference> occlusion_;  // shared: copies of a reference share it
};

// The per-pair constants of the warp from `reference` to `desired`.
struct WarpPlan {
  Mat3 A;        // P'⁻¹·P
  Vec3 e;        // P'⁻¹·(C − C')
  Vec3 epipole;  // (ex, ey, ew) = P⁻¹·(C' − C): the desired centre seen from the reference
  static WarpPlan create(const View& reference, const View& desired);

  // x̄' for the reference sample (x, y, δ): its pixel is (x̄'₀/x̄'₂, x̄'₁/x̄'₂), and it lies in
  // front of the desired view only if x̄'₂ > 0.
  Vec3 warp(double x, double y, double delta) const { return A * Vec3{x, y, 1.0} + e * delta; }
};

// A run of indices begin, begin+step, ... up to (not including) end; step is +1 or -1.
struct IndexRun {
  int begin = 0, end = 0, step = 1;
  int size() const { return (end - begin) * step; }
  bool operator==(const IndexRun&) const = default;
  // Calls visit(i) for each index in order. The bounds are copied first: a kernel's byte
  // stores may alias anything, and bounds read through the run would be reloaded after each.
  template <typename Visit>
  void for_each(Visit&& visit) const {
    const int b = begin, e = end, s = step;
    for (int i = b; i != e; i += s) visit(i);
  }
};

// The occlusion-compatible enumeration (spec/conventions.md, "Occlusion-compatible order") of the
// reference's pixels or of its 2x2 facets, as runs of columns and rows. Paint order: for each row
// run, for each row in it, for each column run, for each column in it. Row-major traversal of the
// two 1-D orders is a linear extension of their product, which is all the painter's algorithm
// needs.
//   ew > 0: toward the epipole; ew < 0: away from it; ew = 0: toward the direction (ex, ey).
// Pixels: at most two runs per axis (split at k = ⌊x*⌋, clamped to [−1, n−1]).
// Facets (cells i = 0..n−2): the cell holding x* is shared by both sides and is its own run,
// painted last when ew > 0 and first when ew < 0: up to three runs per axis.
struct OcclusionOrder {
  std::vector<IndexRun> columns;
  std::vector<IndexRun> rows;

  static OcclusionOrder for_pixels(const Vec3& epipole, int width, int height);
  static OcclusionOrder for_facets(const Vec3& epipole, int width, int height);
  // The traversal, written once for every kernel: row(y) for each row in paint order, and
  // within a row, column(x) for each column in paint order. Kernels do their per-row work
  // (warping a whole row in memory order, which vectorises) in row() and paint in column order
  // with for_each_column().
  template <typename Row>
  void for_each_row(Row&& row) const {
    for (const IndexRun& r : rows) r.for_each(row);
  }
  template <typename Column>
  void for_each_column(Column&& column) const {
    for (const IndexRun& c : columns) c.for_each(column);
  }
  // Calls visit(x, y) in paint order.
  template <typename Visit>
  void for_each(Visit&& visit) const {
    for_each_row([&](int y) { for_each_column([&](int x) { visit(x, y); }); });
  }
};

enum class Reconstruction {
  kPoints,  // each sample paints the one pixel it lands in
  kSplats,  // each sample paints a box sized from the warp's local Jacobian
  kFacets,  // each 2x2 neighbourhood is two triangles, rasterised; broken at discontinuities
};

// "points", "splats" or "facets" (the tools' and bindings' names); anything else: nothing.
std::optional<Reconstruction> parse_reconstruction(std::string_view name);

struct WarpOptions {
  Reconstruction reconstruction = Reconstruction::kFacets;
  // A facet triangle is not drawn (the mesh is broken) when its corners are not one surface:
  // the relative δ jump (max − min) / max exceeds `break_relative_delta` AND the corners'
  // parallax relative to each other (how far apart the δ differences move them in the
  // desired view) exceeds `break_parallax_px`. Both tests are independent of P's scale; the
  // second keeps distant, grazing surfaces (large relative but tiny absolute change) whole.
  double break_relative_delta = 0.05;
  double break_parallax_px = 1.0;
  // Upper bounds on a splat's side and a facet's extent in the desired view, in pixels:
  // near w' = 0 the warp's Jacobian explodes.
  double max_splat_px = 8;
  double max_facet_extent_px = 64;
};

// The desired view's image: colour, the warped generalized disparity δ' = δ / w' (relative
// to the desired view's P; NaN where nothing landed) and the holes (1 = never covered).
struct WarpedImage {
  Image colour;
  DeltaMap delta;
  Mask holes;
  void reset(int width, int height);  // reallocates only when the size changes
  double hole_fraction() const;
};

// Warps `reference` to `desired` in occlusion-compatible order (no Z-buffer).
WarpedImage warp(const Reference& reference, const View& desired, const WarpOptions& options = {});
// The same into `out`, reusing its storage.
void warp_into(const Reference& reference, const View& desired, const WarpOptions& options,
               WarpedImage& out);

// Warps `reference` into the holes of `out` (already the desired size) only: each hole that
// this reference covers gets what warp_into() would give it, every other pixel stays as it
// is. The paper's second reference: it adds what the nearest one could not see, at a small
// part of a whole warp's cost where the kernel paints holes directly (points and splats).
void warp_into_holes(const Reference& reference, const View& desired, const WarpOptions& options,
                     WarpedImage& out);

// The plain definition, for tests and benchmarks: every sample fully re-projected
// (X = C + d/δ, then projected into the desired view) and point-splatted with a Z-buffer on δ'
// (the larger wins; ties keep the first in raster order).
WarpedImage warp_reference_zbuffer(const Reference& reference, const View& desired);

}  // namespace stereocast
