// Graceful edges of the declared viewing zone (spec/display.md, "The declared zone"): a head
// past the zone's edge has its virtual eyes eased back toward it, so a viewer who leans out
// of what the broadcaster vouches for sees the picture stop following, smoothly, instead of
// ever larger holes.
#pragma once

#include "stereocast/access_unit.h"
#include "stereocast/display.h"
#include "stereocast/placement.h"

namespace stereocast {

// Per axis, a coordinate c past an edge e of the box by d = c − e (> 0) goes to
// e + s·(1 − exp(−d/s)): unchanged inside, continuous with slope 1 at the edge, and never
// more than s past it. `softness` s > 0.
Vec3 ease_into_zone(const Vec3& point, const ViewingZone& zone, double softness);

// Both eyes moved by the same offset, the one that eases their midpoint (in the scene frame,
// with a softness of one interpupillary distance there), so the pair keeps its IPD and its
// orientation. Eyes in the tracker frame, as eyes_for_pose gives them.
EyePair ease_eyes(const EyePair& eyes, const ViewingZone& zone, const Placement& placement,
                  double ipd_m);

}  // namespace stereocast
