// Lens distortion undone before anything matches: a rig camera with a `distortion` model
// (rig_file.h) has its images resampled onto its ideal pinhole camera, the same K, R, C and
// size, so that every later stage (and the stream) sees straight lines straight.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "stereocast/encoder.h"

namespace stereocast {

class Undistorter {
 public:
  // The resampling map of `camera` (built once, used for every frame). For a camera without
  // distortion the map is empty and apply() returns its input.
  static Result<Undistorter> make(const RigCamera& camera);

  // The ideal camera: `camera` without its distortion.
  const RigCamera& camera() const { return camera_; }

  // `input` seen by the ideal camera: the texture bilinearly resampled (edge pixels repeated
  // where the ideal view sees past the lens's image), a given δ map by its nearest sample (δ
  // is relative to the same P, so its values stay). kSizeMismatch when the input is not the
  // camera's size.
  Result<ViewInput> apply(const ViewInput& input) const;

  // Where the ideal pixel (x, y) lies in the distorted image.
  void distorted_pixel(double x, double y, double& out_x, double& out_y) const;

 private:
  explicit Undistorter(RigCamera camera) : camera_(std::move(camera)) {}
  RigCamera camera_;
  std::optional<LensDistortion> lens_;
  Mat3 K_, K_inverse_;
  std::vector<float> map_x_, map_y_;  // width x height, the distorted position of each pixel
};

}  // namespace stereocast
