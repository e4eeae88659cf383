// What a stream carries, independent of how it is coded: the encoder fills these, the
// bitstream writes and reads them, the decoder renders from them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stereocast/camera.h"
#include "stereocast/image.h"
#include "stereocast/placement.h"

namespace stereocast {

// Timestamps count ticks of numerator/denominator seconds.
struct TimeBase {
  std::uint32_t numerator = 1;
  std::uint32_t denominator = 90000;
  double seconds(std::int64_t ticks) const { return double(ticks) * numerator / denominator; }
};

// A sparse correspondence between two reference views (the paper's "sparse correspondence
// information"): the point (x, y) of this view is the point (other_x, other_y) of view
// `other_view` of the same access unit.
struct SparseCorrespondence {
  float x = 0, y = 0;
  std::uint16_t other_view = 0;
  float other_x = 0, other_y = 0;
};

// What a view's main planes hide (spec/bitstream.md §8.2): the colour and δ of the surface
// behind its depth edges, out to the width a head inside the viewing zone can uncover. A
// sample exists where its δ is known; every sample lies behind the main δ at its pixel. A
// receiver shows it only where no main layer covers a pixel of the eye's image.
struct OcclusionLayer {
  Image colour;    // 8-bit RGB, the view's size (what is under absent samples is not coded)
  DeltaMap delta;  // the view's size, in the view's δ units; NaN = no sample
};

// One reference view: its camera, texture and generalized disparity. δ is relative to
// exactly this view's P (NaN = unknown).
struct ReferenceView {
  std::string name;  // the rig camera's name (letters, digits, '-', '_')
  View view;
  Image texture;   // 8-bit RGB, the view's size
  DeltaMap delta;  // the view's size
  std::vector<SparseCorrespondence> correspondences;
  std::optional<OcclusionLayer> occlusion{};
};

// The region of virtual eye positions the broadcaster vouches for (spec/bitstream.md §8.1):
// an axis-aligned box in the scene frame of the reference cameras, containing their centres.
// Past it a receiver may ease the eyes back toward it (spec/display.md).
struct ViewingZone {
  Vec3 min, max;
  bool contains(const Vec3& p) const {
    return p.x >= min.x && p.y >= min.y && p.z >= min.z && p.x <= max.x && p.y <= max.y &&
           p.z <= max.z;
  }
};

// One frame: everything needed to render it, given the stream header.
struct AccessUnit {
  std::uint64_t index = 0;
  std::int64_t timestamp = 0;  // in the stream's TimeBase
  std::vector<ReferenceView> views;
  std::optional<Placement> placement;  // scene -> tracker frame, if the producer sets one
  std::optional<ViewingZone> zone;     // the declared viewing zone, if the producer sets one
};

}  // namespace stereocast
