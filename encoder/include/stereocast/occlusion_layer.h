// The occlusion layer of each reference view (access_unit.h, OcclusionLayer): what the view's
// main planes hide behind their depth edges, out to the width a head inside the viewing zone
// can uncover. A receiver that moves the eye off a reference centre sees the background
// beside a foreground edge that the reference never saw; without the layer it can only
// guess it, and every receiver guesses alone. The encoder has the other references and the
// time to search, so it fills the layer once for everybody.
//
// Which pixels get a sample. A depth edge is a pair of 4-neighbours, foreground δ_f and
// background δ_b, that the decoder's facet break rule would split: (δ_f − δ_b) / δ_f >
// edge_relative_delta, and the jump's parallax exceeds edge_parallax_px for some eye at a
// corner of the zone. For an eye at C' the background behind a foreground pixel p becomes
// visible where the foreground, displaced by D = x'(p, δ_f) − x'(p, δ_b) relative to the
// background, no longer covers it: the foreground pixels within D of the edge, measured
// against the edge direction. x' is the warp into a virtual view at C' with this view's own P:
// which points a centre sees does not depend on the image plane, so P' = P measures exactly
// the visibility we need in this view's pixels. Per edge the widths along x and along y are
// the largest signed components of D over the zone's eight corners (D is nearly affine in C',
// so the box's extremes are at its corners), plus `width_margin_px`, capped at max_width_px;
// the layer spans them on the foreground side, for as long as the main δ stays foreground
// relative to the edge's background. Rows and columns are swept separately: the union of
// an x-reach and a y-reach is exactly the uncovered L-shape beside a rectangular occluder.
//
// What a sample holds, from the encoder's own inputs only. First the other references (and in
// a sequence what the pixel showed in earlier frames, OcclusionLayerSequence): each
// is warped into this view (point splats) and a pixel keeps the nearest of the samples that
// land behind its main δ by more than `behind_relative_delta`. What no reference saw is
// inpainted: δ continues the background plane across the edge (δ is affine in pixel
// coordinates on a plane, so a line fit along the sweep extrapolates it exactly for planes),
// colour by exemplar inpainting (Criminisi, Pérez & Toyama 2004: fill order by confidence ×
// isophote strength at the front, the best sum-of-squared-differences patch over the known
// pixels, copied in), with sources restricted to the background surface being continued:
// patches whose every pixel is no nearer than the target's background by more than
// edge_relative_delta (the one-surface tolerance of the break rule) nor past the midpoint to
// its foreground. (Allowing any surface behind the foreground, a nearer object beside the
// background was copied into it: on the boxes scene that cost 0.03 SSIM over the
// disocclusions; stereocast-eval-head-motion.)
//
// Every sample lies behind its pixel's main δ by at least behind_relative_delta (relative);
// pixels whose main δ is unknown get none. Pixels without a sample: δ NaN, colour 0.
#pragma once

#include <vector>

#include "stereocast/access_unit.h"
#include "stereocast/status.h"

namespace stereocast {

struct OcclusionLayerOptions {
  // Upper bound on the layer's width beside one edge, in pixels: an eye far past the zone
  // (or one close to the foreground) would otherwise ask for the whole image.
  int max_width_px = 96;
  // Pixels added to the estimated width: the decoder breaks its mesh a pixel before the
  // edge, and the width is an estimate (D is taken at the edge, not across the layer).
  int width_margin_px = 1;
  // A unit without a viewing zone is taken to be viewed from the bounding box of its
  // reference centres grown on every side by default_reach times the largest distance
  // between two centres (a box three baselines wide along a pair's baseline for 1.0, and
  // empty for a lone view: nothing to uncover without a declared zone).
  double default_reach = 1.0;
  // The edge test, as the decoder's facet break rule (WarpOptions).
  double edge_relative_delta = 0.05;
  double edge_parallax_px = 1.0;
  // A warped sample is behind the main surface when δ' < (1 − this) · δ_main.
  double behind_relative_delta = 0.02;
  // Whether what no reference saw is inpainted; off, the layer holds only what another
  // reference saw. Inpainted texture is plausible, not true: on the synthetic scenes it
  // scores below the receiver's own fill in PSNR over thin disocclusions
  // (stereocast-eval-head-motion), so a producer may prefer to send only what was seen.
  bool inpaint = true;
  // Exemplar inpainting: patches of (2·patch_radius + 1)² pixels, sources whose centres lie
  // within search_radius_px of the target's centre (in x and in y).
  int patch_radius = 3;
  int search_radius_px = 24;
};

// Fills unit.views[i].occlusion for every view, or resets it to empty when the view has no
// depth edge that needs one (no layer sample at all). The layers depend only on the views'
// cameras, textures and δ, on unit.zone and on the options (deterministic; between two other
// references whose samples land on one pixel with exactly equal δ the earlier view wins).
// Single-threaded.
// Errors (the unit is left unchanged): kSizeMismatch when a view's texture or δ does not
// have the view's size, kInvalidArgument when a texture is not 3-channel, a δ map not
// 1-channel, the zone is not finite, or an option is out of range (negative widths or reach,
// patch_radius outside 1..8, search_radius_px < 1, relative thresholds outside [0, 1)).
Status add_occlusion_layers(AccessUnit& unit, const OcclusionLayerOptions& options = {});

// The layers of a sequence, unit after unit: temporal background accumulation. A still
// camera sees, over time, background that a moving object hid in any one frame. Each view
// remembers the farthest surface each of its pixels has shown (colour and δ), and a layer
// pixel that no other reference sees now takes what the pixel showed before, when that lies
// behind its surface now; only what was never seen is inpainted. The memory is per camera and
// starts afresh when a view's camera, size or the view count changes, or when its picture
// changed since the previous unit as a moving camera's does (the median change in time is
// half the median change between neighbouring pixels or more: the camera moved in the world,
// or the scene cut, and what it remembers belongs to another place). Errors as
// add_occlusion_layers; a failed unit leaves the memory as it was.
class OcclusionLayerSequence {
 public:
  explicit OcclusionLayerSequence(OcclusionLayerOptions options = {});
  Status add(AccessUnit& unit);
  void reset();
  // Of the last unit's layer samples, the share taken from earlier units.
  double remembered_fraction() const { return remembered_fraction_; }

 private:
  OcclusionLayerOptions options_;
  std::vector<OcclusionLayer> memories_;  // per view: the farthest surface each pixel showed
  std::vector<View> cameras_;
  std::vector<Image> previous_;  // the last unit's textures, to tell a still camera
  double remembered_fraction_ = 0;
};

}  // namespace stereocast
