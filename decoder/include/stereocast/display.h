// The head-tracked display (McMillan & Bishop §3): screen, viewer, tracker pose, eyes, and
// the similarity transform that places the scene in front of the screen.
//
// Everything here is in the tracker's frame, in metres. Conventions (spec/conventions.md, "The
// head-tracked display"): the screen's pixel (0,0) centre is S0, its unit axes ĥ (right) and v̂
// (down); n̂ = ĥ × v̂ points into the screen, away from the viewer. For an eye at E the off-axis
// projection is U' = (W/Nx)·ĥ, V' = (H/Ny)·v̂, O' = S0 − E: both eyes share U', V', only O' follows
// the eye.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "stereocast/camera.h"
#include "stereocast/geometry.h"
#include "stereocast/image.h"
#include "stereocast/placement.h"
#include "stereocast/status.h"

namespace stereocast {

struct Screen {
  Vec3 origin;             // S0: centre of pixel (0,0), metres
  Vec3 right{1, 0, 0};     // ĥ, unit
  Vec3 down{0, 1, 0};      // v̂, unit, orthogonal to ĥ
  double width_m = 0.6;    // W
  double height_m = 0.34;  // H
  int width_px = 1920;     // Nx
  int height_px = 1080;    // Ny
};

struct Viewer {
  double ipd_m = 0.063;
  Vec3 receiver_to_eyes_m{0, 0,
                          0};  // o: receiver origin -> point between the eyes (receiver coords)
  Vec3 eye_axis{1, 0, 0};      // â: receiver axis from the left eye toward the right eye
  double nominal_distance_m = 0.6;  // viewing distance of the nominal eye position
};

class Display {
 public:
  // Validates: finite values, positive sizes and resolution, unit and orthogonal screen axes
  // (to 1e-6), a unit eye axis, a positive IPD and nominal distance (kInvalidArgument), lengths
  // and coordinates within 1e6 m (beyond: implausible, kInvalidArgument), and a resolution
  // within limits::kMaxSide (kLimitExceeded), so no eye image beyond the limits can exist.
  static Result<Display> create(const Screen& screen, const Viewer& viewer);

  const Screen& screen() const { return screen_; }
  const Viewer& viewer() const { return viewer_; }
  Vec3 normal() const;       // n̂ = ĥ × v̂, into the screen
  Vec3 centre() const;       // the screen's centre point
  Vec3 nominal_eye() const;  // centre − nominal_distance · n̂
  // The off-axis view of an eye at E (kEyeBehindScreen when (E − S0)·n̂ >= 0,
  // kInvalidArgument when E is not finite or more than 1e6 m from the origin). Its size is the
  // screen's resolution.
  Result<View> eye_view(const Vec3& eye) const;

 private:
  Display(const Screen& s, const Viewer& v) : screen_(s), viewer_(v) {}
  Screen screen_;
  Viewer viewer_;
};

// A screen centred on the tracker origin in the frame the sample files use: x right, y up,
// the viewer on the +z side (n̂ = −z), with a default viewer at `nominal_distance_m`.
Result<Display> centred_display(double width_m, double height_m, int width_px, int height_px,
                                double nominal_distance_m);

// A tracker sample: the receiver's pose M = [R | p] (receiver -> tracker).
struct Pose {
  Mat3 R = Mat3::identity();
  Vec3 p;
};

// From a row-major 4x4 matrix. Fails on NaN/inf, a position beyond 1e6 m, a last row other
// than (0 0 0 1), or an upper-left 3x3 that is not a rotation (to 1e-4, trackers are not exact).
// The pose's R is the rotation nearest to that 3x3 (its polar factor), so the eyes stay exactly IPD
// apart.
Result<Pose> pose_from_matrix(const std::array<double, 16>& row_major);
// From a position and a unit quaternion (w, x, y, z); the quaternion is normalised, and a
// zero or non-finite one, or a position beyond 1e6 m, is an error.
Result<Pose> pose_from_quaternion(const Vec3& position, double qw, double qx, double qy, double qz);

struct EyePair {
  Vec3 left, right;
};

// m = p + R·o; left = m − (IPD/2)·R·â, right = m + (IPD/2)·R·â.
EyePair eyes_for_pose(const Display& display, const Pose& pose);

// The default placement (spec/conventions.md, "The head-tracked display"): the mean of
// `reference_centres` (the unit's reference centres, view 0's among them) at the display's
// nominal eye, so that for a pair the nominal eyes sit symmetric about the middle of the
// baseline and a head swaying about its rest position moves as far from both references;
// view 0's optical axis along n̂ through the screen centre, its image x axis along ĥ; and the
// scale chosen so that the median depth (along the optical axis) of view 0's known δ samples
// lies on the screen plane (the lower median, δ = 0 counting as infinitely far). Fails
// (kSizeMismatch) when delta0's size is not view 0's, and (kInvalidArgument) when fewer than
// half the known samples are at finite depth (δ > 0), none is known, or a centre is not finite.
Result<Placement> default_placement(const Display& display, const View& view0,
                                    const DeltaMap& delta0,
                                    std::span<const Vec3> reference_centres);
// The same for view 0 alone (its centre at the nominal eye).
Result<Placement> default_placement(const Display& display, const View& view0,
                                    const DeltaMap& delta0);

}  // namespace stereocast
