// Giving the unreliable pixels of a colour segment the disparity plane that explains the
// segment best.
//
// Pixel-wise repair can only re-match a pixel on its own window. A structure a few pixels
// thin (a lamp's arm, a cable) or the band beside a depth step keeps failing there, because
// every window is mostly the other surface. A colour segment of the image is, by contrast,
// usually one surface, and its reliable pixels (left-right consistent and of the same colour
// as their match) or its neighbours' give the few planes it can lie on. Each segment whose
// pixels are largely unreliable tries those planes, scored by its own pixels' colour
// agreement with the other view (a pixel that a plane puts behind the other view's surface
// counts as occluded, at a fixed cost), and its unreliable pixels take the best plane when it
// explains the segment clearly better than the disparities it has. In the other segments, the
// pixels off the plane that most of the segment lies on take it, when on it they agree with
// the other view at least as well. This is the plane fitting of segment-based stereo (Tao,
// Sawhney & Kumar 2001; Bleyer & Gelautz 2005), used here as a repair after the pixel-wise
// stages rather than as the matcher itself.
#pragma once

#include <vector>

#include "stereo_side.h"

namespace stereocast::encoder_internal {

struct SegmentPlaneRepairParameters {
  // Felzenszwalb–Huttenlocher graph segmentation of each view: smoothing sigma, the
  // segmentations repaired at in turn, and minimum segment size in pixels.
  double segmentation_sigma = 0.5;
  struct Segmentation {
    float scale;         // k: larger, larger segments
    double chroma_gain;  // 0: on RGB; else on CIE Lab with a* and b* scaled by this
  };
  // Two on RGB, fine then coarse; then one on chroma, fine: a structure a few pixels thin
  // and of its own hue but of the background's lightness (a lamp's arm before paper) is
  // merged into the background on RGB, and kept apart where hue counts for more.
  std::vector<Segmentation> segmentations = {{300, 0}, {4000, 0}, {150, 3}};
  int segmentation_min_size = 20;
  // A pixel is reliable when the views confirm each other there and its colour agrees with
  // its match's (StereoSide::reliable); the other view occludes a plane's pixel where it is
  // nearer by more than agreement.consistency_px.
  AgreementThresholds agreement;
  // Segments with at least this share of unreliable pixels are repaired.
  double unreliable_share = 0.3;
  // Per-pixel colour cost truncation and the cost of a pixel a plane puts out of sight.
  double truncation = 40;
  double occlusion_cost = 15;
  // No plane may put a segment more than this many px behind the farthest median disparity of
  // it and its neighbours.
  double behind_neighbours = 1.0;
  // A plane is taken when its cost is below this share of the segment's current cost.
  double improvement = 0.8;
  // The segments not repaired so: where at least planar_share of a segment lies within
  // planar_tolerance px of the plane fitted to all its pixels, the pixels off it take the
  // plane, if on it they agree with the other view at least as well as they do now.
  double planar_share = 0.4;
  double planar_tolerance = 2.0;
  int passes = 2;  // left, right, left, ... repaired in turn, each seeing the other's latest
  int threads = 1;
};

// Repairs both views in place; returns how many pixels changed.
long repair_segment_planes(PairDisparities& pair, const Image& left, const Image& right,
                           DisparityRange range, const SegmentPlaneRepairParameters& parameters);

}  // namespace stereocast::encoder_internal
